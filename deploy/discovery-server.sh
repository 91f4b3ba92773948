#!/usr/bin/env bash
# deploy/discovery-server.sh IP PORT [ID]: a Fast DDS discovery server (fast-discovery-server of
# fastdds-tools) for FCS clients, listening on IP:PORT only, UDP only, as server ID (default 0: the
# position in the clients' --discovery-server list). The server gets a participant profile written
# for IP (to $FCS_RUNTIME_DIR, default $TMPDIR or /tmp), so that it listens and answers on IP
# alone. The script execs the server (same pid), which stops on SIGINT only. deploy/launch.sh
# --hosts runs it.
set -euo pipefail
[[ $# -ge 2 && $# -le 3 ]] || { echo "usage: $0 IP PORT [ID]" >&2; exit 2; }
ip=$1 port=$2 id=${3:-0}
[[ $ip =~ ^[0-9]+\.[0-9]+\.[0-9]+\.[0-9]+$ ]] || { echo "discovery-server: '$ip' is not an IPv4 address" >&2; exit 2; }
[[ $port =~ ^[0-9]+$ && $port -ge 1 && $port -le 65535 ]] ||
  { echo "discovery-server: port '$port' is not in 1..65535" >&2; exit 2; }
[[ $id =~ ^[0-9]+$ && $id -le 255 ]] || { echo "discovery-server: id '$id' is not in 0..255" >&2; exit 2; }
command -v fast-discovery-server >/dev/null ||
  { echo "discovery-server: fast-discovery-server not found (Debian package fastdds-tools)" >&2; exit 1; }

profile=${FCS_RUNTIME_DIR:-${TMPDIR:-/tmp}}/fcs-discovery-server-$ip-$port.xml
cat >"$profile" <<XML
<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>fcs_server_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>$ip</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="fcs_discovery_server" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>fcs_server_udp</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SERVER</discoveryProtocol>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
XML
exec fast-discovery-server -i "$id" -l "$ip" -p "$port" -x "$profile"

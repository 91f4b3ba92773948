#!/usr/bin/env bash
# Bad network options are clear errors (exit 2, naming the option and the value) or bounded waits
# that name what they waited for, never a silent hang:
#   --interface not an address, not an address of this host; --peers not an address or without
#   --interface; --discovery-server without a port, with a bad port, together with --peers;
#   --run with characters a partition name must not have; an unreachable discovery server: the
#   start gate ends after match_timeout_s naming the server (exit 3), fcs-fault after its timeout (exit 1).
# usage: test_network_options.sh DOMAIN
source "$(dirname "$0")/lib.sh"
domain=$1
scenario=$(short_scenario paper-deadzone 1)
rm "$work/config/services.yaml"
sed -e 's/^match_timeout_s: .*/match_timeout_s: 3/' "$FCS_SOURCE_DIR/config/services.yaml" >"$work/config/services.yaml"
plant=("$FCS_BIN_DIR/fcs-plant" --scenario "$scenario" --domain "$domain" --out "$work/out")

# expect CODE MESSAGE COMMAND...: COMMAND exits CODE within 20 s and says MESSAGE on stderr.
expect() {
  local code=$1 message=$2 rc
  shift 2
  timeout 20 "$@" >"$work/out.txt" 2>"$work/err.txt"
  rc=$?
  [[ $rc -ne 124 ]] || fail "hung: $*"
  [[ $rc -eq $code ]] || fail "exit $rc, expected $code: $* ($(tail -n 2 "$work/err.txt"))"
  grep -qF -- "$message" "$work/err.txt" || fail "no '$message' from $*: $(tail -n 2 "$work/err.txt")"
}
expect 2 "--interface (FCS_INTERFACE) 'eth0': not an IPv4 address" "${plant[@]}" --interface eth0 --check
expect 2 "--interface (FCS_INTERFACE) 10.254.254.254: no interface of this host has that address" \
  "${plant[@]}" --interface 10.254.254.254 --check
expect 2 "--interface (FCS_INTERFACE) 10.254.254.254: no interface" \
  env FCS_INTERFACE=10.254.254.254 "${plant[@]}" --check
expect 2 "--peers (FCS_PEERS) 'host-b': not an IPv4 address" "${plant[@]}" --interface 127.0.0.1 --peers host-b --check
expect 2 "--peers (FCS_PEERS) needs --interface" "${plant[@]}" --peers 127.0.0.1 --check
expect 2 "'127.0.0.1': expected IP:PORT" "${plant[@]}" --discovery-server 127.0.0.1 --check
expect 2 "port '70000' is not in 1..65535" "${plant[@]}" --discovery-server 127.0.0.1:70000 --check
expect 2 "--peers and --discovery-server exclude each other" \
  "${plant[@]}" --interface 127.0.0.1 --peers 127.0.0.1 --discovery-server 127.0.0.1:11811 --check
expect 2 "--keystore with --discovery-server: Fast DDS 2.9 has no secure discovery server" \
  "${plant[@]}" --keystore "$work" --run r --discovery-server 127.0.0.1:11811 --check
expect 2 "--keystore needs a run identity" "${plant[@]}" --keystore "$work" --check
expect 2 "--run (FCS_RUN) 'a run': 1 to 64 characters" "${plant[@]}" --run "a run" --check
expect 2 "--interface (FCS_INTERFACE) 'x': not an IPv4 address" \
  "$FCS_BIN_DIR/fcs-fault" list --domain "$domain" --interface x
expect 2 "--interface (FCS_INTERFACE) 'x': not an IPv4 address" \
  "$FCS_BIN_DIR/fcs-monitor" --once --domain "$domain" --interface x
expect 2 "--interface (FCS_INTERFACE) 'x': not an IPv4 address" \
  "$FCS_BIN_DIR/fcs-record" -o "$work/r.mcap" --domain "$domain" --interface x
# Nothing listens on port 9 of loopback: a bounded wait naming the server.
expect 3 "never reached discovery server 0 at 127.0.0.1:9" "${plant[@]}" --discovery-server 127.0.0.1:9
expect 1 "no actuator_bank answered on domain $domain within 1.0 s" \
  "$FCS_BIN_DIR/fcs-fault" list --domain "$domain" --discovery-server 127.0.0.1:9 --timeout-s 1
note "every bad option refused with its reason; an unreachable server named after a bounded wait"

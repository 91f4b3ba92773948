# shellcheck shell=bash
# Shared by the multi-host tests (sourced): tests/integration/lib.sh plus a network of namespaces
# that the test builds with deploy/netns.sh and removes on exit, and inventories for it.
source "$FCS_SOURCE_DIR/tests/integration/lib.sh"
netns=$FCS_SOURCE_DIR/deploy/netns.sh
# shellcheck disable=SC2034 # for the tests that source this
netfault=$FCS_SOURCE_DIR/deploy/netfault.sh

# Each test its own namespaces and subnet, so that tests never share a network.
ns_prefix=fm$$
ns_subnet=10.$((($$ % 200) + 20)).$((($$ / 200) % 250))
ns_made=0

remove_hosts() {
  if [[ $ns_made -eq 1 ]]; then "$netns" down --prefix "$ns_prefix" >/dev/null 2>&1 || true; fi
}
multihost_cleanup() {
  cleanup
  remove_hosts
}
trap multihost_cleanup EXIT

# make_hosts N: namespaces ${ns_prefix}1..N at ${ns_subnet}.1..N.
make_hosts() {
  ns_made=1
  "$netns" up "$1" --prefix "$ns_prefix" --subnet "$ns_subnet" >"$work/hosts.txt" 2>"$work/netns.err" ||
    fail "deploy/netns.sh up $1 failed: $(cat "$work/netns.err")"
}
host_ns() { echo "$ns_prefix$1"; }
host_ip() { echo "$ns_subnet.$1"; }
in_host() {
  local h=$1
  shift
  ip netns exec "$(host_ns "$h")" "$@"
}

# write_inventory FILE [DISCOVERY_PORT]: the three-host layout of config/hosts/netns-three.yaml on
# this test's namespaces; with a port, a discovery server on host 1.
write_inventory() {
  local file=$1 port=${2:-}
  cat >"$file" <<YAML
hosts:
  - name: sim
    address: $(host_ip 1)
    prefix: ip netns exec $(host_ns 1)
    services: [plant, guidance]
  - name: flight-computer
    address: $(host_ip 2)
    prefix: ip netns exec $(host_ns 2)
    services: [controller, allocator]
  - name: actuators
    address: $(host_ip 3)
    prefix: ip netns exec $(host_ns 3)
    services: [actuator_bank]
recorder: sim
YAML
  if [[ -n $port ]]; then printf 'discovery_server:\n  host: sim\n  port: %s\n' "$port" >>"$file"; fi
}

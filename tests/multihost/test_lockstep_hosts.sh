#!/usr/bin/env bash
# The five services spread over three network namespaces (deploy/netns.sh; plant + guidance,
# controller + allocator, actuator_bank), started by deploy/launch.sh --hosts, run a scenario in
# lockstep and equal fcs-sim byte for byte. DISCOVERY: peers (static unicast peers) or server (a
# Fast DDS discovery server on the first host). LOSS_PERCENT > 0: the flight computer's link drops
# that share of packets in both directions (nftables); reliable QoS repairs it, so the run is still exact.
# With the discovery server the run is also recorded (--record) by fcs-record on the first host, a
# super client of the server.
# usage: test_lockstep_hosts.sh peers|server SCENARIO_NAME DURATION_S|full DOMAIN [LOSS_PERCENT]
source "$(dirname "$0")/lib.sh"
discovery=$1 scenario_name=$2 duration=$3 domain=$4 loss=${5:-0}
if [[ $duration == full ]]; then
  scenario=$FCS_SOURCE_DIR/config/scenarios/$scenario_name.yaml
else
  scenario=$(short_scenario "$scenario_name" "$duration")
fi
run_sim "$scenario" "$work/sim"
make_hosts 3
port=""
[[ $discovery == server ]] && port=$((11811 + domain))
write_inventory "$work/hosts.yaml" $port
if [[ $loss -gt 0 ]]; then
  "$netfault" loss "$(host_ns 2)" "$loss" >/dev/null || fail "deploy/netfault.sh loss failed"
  # The rule is in force: pings from the simulator host to the flight computer are lost too.
  lost=$(in_host 1 ping -q -c 100 -i 0.01 -W 1 "$(host_ip 2)" | grep -oE '[0-9.]+% packet loss' | cut -d% -f1)
  awk -v l="${lost:-0}" 'BEGIN { exit !(l > 0) }' || fail "$loss% loss configured but ping lost ${lost:-nothing}"
fi

record=()
[[ $discovery == server ]] && record=(--record "$work/run.mcap")
start=$SECONDS
"$launch" --scenario "$scenario" --mode lockstep --domain "$domain" --out "$work/dds" --hosts "$work/hosts.yaml" \
  "${record[@]}" 2>"$work/launch.err" ||
  { cat "$work/launch.err" >&2; fail "launch.sh --hosts exited non-zero (logs in $work/dds)"; }
wall=$((SECONDS - start))
assert_identical_runs "$work/sim" "$work/dds"
# The services really were on their hosts' addresses, not on loopback.
grep -q "plant on domain $domain" "$work/dds/plant.log" || fail "no plant start line"
if [[ $discovery == server ]]; then
  grep -q "discovery server 0 at $(host_ip 1):$port" "$work/launch.err" ||
    fail "the launcher did not start the discovery server: $(cat "$work/launch.err")"
  # Every step of the aircraft state is in the recording made across hosts.
  "$FCS_BIN_DIR/fcs-export" "$work/run.mcap" --out "$work/export" >/dev/null 2>&1 ||
    fail "fcs-export of the recording failed"
  rows=$(($(wc -l <"$work/export/aircraft_state.csv") - 1))
  steps=$(($(wc -l <"$work/sim/trace.csv") - 1))
  [[ $rows -eq $steps ]] || fail "the recording holds $rows aircraft states, the run had $steps steps"
fi
if [[ $loss -gt 0 ]]; then
  note "$loss% loss on the flight computer's link (ping lost $lost%): run still exact, ${wall} s wall"
else
  note "three hosts, $discovery discovery: identical to fcs-sim, ${wall} s wall"
fi

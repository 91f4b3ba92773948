#!/usr/bin/env bash
# Services started by hand in namespaces with only the documented options (docs/DEPLOY.md): each
# gets FCS_INTERFACE (its host's address), FCS_PEERS (every host's) and FCS_RUN from the
# environment, as a systemd unit's environment file sets them. They form a working loop: the
# lockstep run equals fcs-sim byte for byte.
# usage: test_by_hand.sh DOMAIN
source "$(dirname "$0")/lib.sh"
domain=$1
scenario=$(short_scenario paper-deadzone 3)
run_sim "$scenario" "$work/sim"
make_hosts 4
peers="$(host_ip 1),$(host_ip 2),$(host_ip 3),$(host_ip 4)"
mkdir -p "$work/dds"
declare -A pid_of
# start HOST SERVICE [ARGS...]
start() {
  local h=$1 s=$2
  shift 2
  in_host "$h" env FCS_INTERFACE="$(host_ip "$h")" FCS_PEERS="$peers" FCS_RUN=by-hand \
    "$FCS_BIN_DIR/fcs-${s//_/-}" --scenario "$scenario" --mode lockstep --domain "$domain" "$@" \
    >"$work/dds/$s.log" 2>&1 &
  pid_of[$s]=$!
  background_pids+=("$!")
}
start 3 actuator_bank
start 2 allocator
start 2 controller
start 1 guidance
start 1 plant --out "$work/dds"
wait "${pid_of[plant]}" || fail "fcs-plant exited $? (see $work/dds/plant.log)"
for s in guidance controller allocator actuator_bank; do
  wait "${pid_of[$s]}" || fail "$s exited $? (see $work/dds/$s.log)"
done
assert_identical_runs "$work/sim" "$work/dds"
grep -q "run by-hand" "$work/dds/plant.log" || fail "the plant did not take FCS_RUN"
note "five services by hand on three namespaces (FCS_INTERFACE, FCS_PEERS, FCS_RUN): identical to fcs-sim"

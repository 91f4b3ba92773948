#!/usr/bin/env bash
# Realtime over three namespaces; the actuator bank's host is cut off (nftables drops everything on
# its link) for CUT_S seconds once the run has flown 1 s (its trace.csv), then healed. What docs/RESILIENCE.md and docs/DEPLOY.md state:
#   1. the bank, its surface_command gone, enters the fail-safe (hold, then slew) and leaves it when
#      the commands return; the cut is shorter than the status lease, so nobody is declared lost;
#   2. the run completes: every service exits 0 and the trace has every step.
# usage: test_realtime_partition.sh DOMAIN [CUT_S]
source "$(dirname "$0")/lib.sh"
domain=$1 cut_s=${2:-1}
scenario=$(short_scenario paper-deadzone 6)
make_hosts 3
write_inventory "$work/hosts.yaml"

launch_background "$work/dds" --scenario "$scenario" --mode realtime --domain "$domain" --hosts "$work/hosts.yaml"
wait_for 30 "the run flying 1000 steps" trace_has_rows "$work/dds/trace.csv" 1000
"$netfault" partition "$(host_ns 3)" || fail "deploy/netfault.sh partition failed"
sleep "$cut_s"  # the cut itself: it lasts CUT_S s, shorter than the status lease
"$netfault" heal "$(host_ns 3)" || fail "deploy/netfault.sh heal failed"
wait "$launch_pid" || { cat "$work/dds.err" >&2; fail "launch.sh exited non-zero after the partition (logs in $work/dds)"; }

steps=$(($(wc -l <"$work/dds/trace.csv") - 1))
[[ $steps -eq 6000 ]] || fail "trace.csv has $steps steps, expected 6000"
bank=$work/dds/actuator_bank.log
grep -qiE "fail-safe" "$bank" || fail "the actuator bank never entered the fail-safe during the cut (see $bank)"
grep -qiE "surface commands returned|resum" "$bank" || fail "the actuator bank did not leave the fail-safe (see $bank)"
for s in plant guidance controller allocator; do
  ! grep -q "actuator_bank lost" "$work/dds/$s.log" || fail "$s declared the bank lost during a ${cut_s} s cut"
done
note "bank cut off ${cut_s} s: fail-safe entered and left, run complete (6000 steps), every service exit 0"

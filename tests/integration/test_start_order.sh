#!/usr/bin/env bash
# The services may start in any order (the plant waits until all five are READY): reverse and
# random orders, with a gap between starts so that the order matters, still give fcs-sim's numbers.
# usage: test_start_order.sh reverse|random DOMAIN
source "$(dirname "$0")/lib.sh"
order=$1 domain=$2
clean_shm_leftovers

scenario=$(short_scenario paper-deadzone 2)
run_sim "$scenario" "$work/sim"
"$launch" --scenario "$scenario" --domain "$domain" --out "$work/dds" --order "$order" --start-gap-ms 400 \
  2>"$work/launch.err" || { cat "$work/launch.err" >&2; fail "launch.sh exited non-zero"; }
started=$(grep -o 'started (in this order) .*' "$work/launch.err")
note "$started"
if [[ $order == reverse ]]; then
  [[ $started == "started (in this order) plant guidance controller allocator actuator_bank" ]] ||
    fail "services were not started in reverse order: $started"
fi
assert_identical_runs "$work/sim" "$work/dds"
note "identical to fcs-sim's"

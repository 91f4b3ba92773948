#!/usr/bin/env bash
# A host that never comes up: the actuator bank's namespace is cut off from the start. The start
# gates name what they wait for, the run stalls at startup (exit 3 after match_timeout_s) and
# deploy/launch.sh exits 3 naming the service.
# usage: test_host_never_up.sh DOMAIN
source "$(dirname "$0")/lib.sh"
domain=$1
scenario=$(short_scenario paper-deadzone 2)
# A short start gate, so that the test waits seconds, not the default 30.
rm "$work/config/services.yaml"
sed -e 's/^match_timeout_s: .*/match_timeout_s: 4/' "$FCS_SOURCE_DIR/config/services.yaml" >"$work/config/services.yaml"
grep -q "^match_timeout_s: 4" "$work/config/services.yaml" || fail "could not set match_timeout_s"
make_hosts 3
write_inventory "$work/hosts.yaml"
"$netfault" partition "$(host_ns 3)" || fail "deploy/netfault.sh partition failed"

"$launch" --scenario "$scenario" --mode lockstep --domain "$domain" --out "$work/dds" --hosts "$work/hosts.yaml" \
  2>"$work/launch.err"
rc=$?
[[ $rc -eq 3 ]] || { cat "$work/launch.err" >&2; fail "launch.sh exited $rc, expected 3"; }
# The start gates name the unreachable service from both sides: the allocator waits for
# actuator_bank (its own gate, or the plant's FAILED status, both after 4 s, whichever comes first),
# the cut-off actuator_bank for everyone it talks to.
grep -q "after 4 s: .*waiting for actuator_bank" "$work/dds/allocator.log" ||
  fail "the allocator's start gate did not name actuator_bank: $(grep -E 'error' "$work/dds/allocator.log" | tail -n 2)"
tail -n 1 "$work/launch.err" | grep -q "failed: .*actuator_bank" ||
  fail "the launcher's verdict does not name actuator_bank: $(tail -n 1 "$work/launch.err")"
note "host never up: exit 3; $(tail -n 1 "$work/launch.err" | cut -c 1-160)"

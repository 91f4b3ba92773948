#!/usr/bin/env bash
# Identity bound to role (docs/SECURITY.md, A compromised host): a key that may publish
# fcs/service_status (every service's grant allows it) cannot speak for another service. During a
# secured lockstep run, the fdir identity's key publishes "plant FAILED" as a participant named
# "plant" from before the run starts to after it ends: every service rejects each such status
# (counted as unexpected_writer, logged with the certificate it came from), and the run goes on,
# identical to fcs-sim. The monitor's and the bridge's keys cannot even create the writer (access
# control). The forger must reach the services' status readers, or the test proves nothing.
# usage: test_secure_forgery.sh FORGE_STATUS KEYSTORE DOMAIN
source "$FCS_SOURCE_DIR/tests/integration/lib.sh"
forge=$1 keystore=$2 domain=$3
run=forgery-$$
scenario=$(short_scenario paper-deadzone 10)

for identity in monitor bridge; do
  rc=0
  "$forge" "$keystore" "$identity" plant "$domain" "$run" 1 >"$work/$identity.out" 2>&1 || rc=$?
  { [[ $rc -eq 3 ]] && grep -q "refused by access control" "$work/$identity.out"; } ||
    fail "the $identity key's status writer was not refused by access control (exit $rc): $(cat "$work/$identity.out")"
done

run_sim "$scenario" "$work/sim"
"$forge" "$keystore" fdir plant "$domain" "$run" 600 >"$work/forge.out" 2>"$work/forge.err" &
forge_pid=$!
background_pids+=("$forge_pid")
wait_for 30 "the forger writing" grep -q "^forge_status: writing" "$work/forge.out"
"$launch" --scenario "$scenario" --mode lockstep --domain "$domain" --out "$work/dds" --secure "$keystore" \
  --run "$run" 2>"$work/launch.err" ||
  { tail -n 20 "$work/launch.err" >&2; fail "the run did not go on: launch.sh exited non-zero (logs in $work/dds)"; }
assert_identical_runs "$work/sim" "$work/dds"
kill -INT "$forge_pid" 2>/dev/null
for service in plant guidance controller allocator actuator_bank; do
  log=$work/dds/$service.log
  grep -q "rejected fcs/service_status sample (unexpected_writer): status of plant written by participant 'plant (certificate fdir)'" "$log" ||
    fail "$service logged no rejection of the forged plant status: $(grep -m 3 'plant' "$log")"
  grep -Eq "$service exits 0: .*unexpected_writer=[1-9]" "$log" ||
    fail "$service's exit line counts no unexpected_writer rejection: $(grep "$service exits" "$log")"
done
note "the fdir key's forged plant FAILED: rejected by all five services, the run identical to fcs-sim"

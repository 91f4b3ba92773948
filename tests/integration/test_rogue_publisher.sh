#!/usr/bin/env bash
# Hostile input on every topic a service reads (SPEC §9), table-driven. fcs-test-bus-probe
# stands in for fcs-guidance and, at a few steps, holds the loop while it sends one table of hostile
# samples -- for each topic (aircraft_state, reference, virtual_command, surface_command,
# surface_state, fault_command, service_status) each kind that applies: NaN, Inf, out of range, a step
# outside the run, a negative step, the wrong time for the step, a duplicate, a reordered (older)
# step, a skipped step, an oversized payload, a payload that is not CDR, an oversized string, an
# undefined enum value, a second publisher (another participant) with plausible values, a status
# spoofing another service. The loop being held, each reader's last accepted step is known, so the
# probe prints the exact rejection count expected per service, topic and kind. Asserted here:
#   1. the run's trace.csv and metrics.json are fcs-sim's, byte for byte (nothing was applied);
#   2. every service logged exactly the expected rejections per topic and kind;
#   3. every service's counters on fcs/service_status (collected by the plant) are exactly the
#      expected totals per kind, all seven kinds (so nothing else was rejected either).
# usage: test_rogue_publisher.sh DOMAIN
source "$(dirname "$0")/lib.sh"
domain=$1
clean_shm_leftovers

scenario=$(short_scenario paper-deadzone 1)
# Every rejection logged one by one, so that the logs can be counted per topic.
rm -f "$work/config/services.yaml"
sed -e 's/^rejection_log_limit: .*/rejection_log_limit: 100000/' "$FCS_SOURCE_DIR/config/services.yaml" \
  >"$work/config/services.yaml"
grep -q '^rejection_log_limit: 100000$' "$work/config/services.yaml" || fail "could not set rejection_log_limit"
run_sim "$scenario" "$work/sim"

out=$work/dds
mkdir -p "$out"
common=(--scenario "$scenario" --domain "$domain")
"$FCS_BIN_DIR/fcs-plant" "${common[@]}" --out "$out" 2>"$out/plant.log" &
plant_pid=$!
background_pids+=("$plant_pid")
others=()
for s in controller allocator actuator_bank; do
  "$FCS_BIN_DIR/fcs-${s//_/-}" "${common[@]}" 2>"$out/$s.log" &
  others+=($!)
  background_pids+=($!)
done
"$FCS_BIN_DIR/fcs-test-bus-probe" hostile "${common[@]}" --burst-steps 200,400,600,800 \
  >"$work/probe.out" 2>"$out/guidance.log" &
probe_pid=$!
background_pids+=("$probe_pid")

wait "$plant_pid"
plant_rc=$?
for p in "${others[@]}"; do wait "$p" || fail "a service exited $? (logs in $out)"; done
wait "$probe_pid"
probe_rc=$?
grep -v '^expect' "$work/probe.out"
[[ $plant_rc -eq 0 ]] || { tail -n 20 "$out/plant.log" >&2; fail "fcs-plant exited $plant_rc"; }
[[ $probe_rc -eq 0 ]] || { tail -n 20 "$out/guidance.log" >&2; fail "the hostile probe exited $probe_rc"; }
grep -q '^hostile: 4 bursts' "$work/probe.out" || fail "the probe did not send its four bursts"

# 1. Nothing hostile was applied.
assert_identical_runs "$work/sim" "$out"
note "output identical to fcs-sim's despite $(sed -n 's/^hostile: 4 bursts, \([0-9]*\).*/\1/p' "$work/probe.out") hostile samples"

# 2. Per service, topic and kind, in the services' own logs (malformed payloads are dropped inside
# the DDS take, before the topic's handler: they are counted per process, checked in 3.).
checked=0
while read -r _ service topic kind n; do
  [[ $kind == malformed ]] && continue
  got=$(grep -c "$service: rejected $topic sample ($kind)" "$out/$service.log")
  [[ $got -eq $n ]] || fail "$service: $got rejections ($kind) on $topic, expected $n"
  checked=$((checked + 1))
done < <(grep '^expect ' "$work/probe.out")
[[ $checked -ge 40 ]] || fail "only $checked (service, topic, kind) rows to check: the table is incomplete"
note "$checked (service, topic, kind) rejection counts as expected in the logs"

# 3. The counters each service published on fcs/service_status, as the plant collected them at the
# end, and the plant's own.
while read -r _ service kind n; do
  if [[ $service == plant ]]; then
    line=$(grep "plant final: deadline misses" "$out/plant.log") || fail "no final summary in the plant's log"
  else
    line=$(grep "plant: $service final: FINISHED" "$out/plant.log") || fail "no final status of $service at the plant"
  fi
  got=$(sed -n "s/.* $kind=\([0-9]*\).*/\1/p;s/.*($kind=\([0-9]*\).*/\1/p" <<<"$line" | head -n 1)
  [[ -n $got ]] || fail "$service: no $kind counter in: $line"
  [[ $got -eq $n ]] || fail "$service: service_status $kind=$got, expected $n"
done < <(grep '^expect-total ' "$work/probe.out")
for s in plant guidance controller allocator actuator_bank; do
  note "$s: $(grep "^expect-total $s " "$work/probe.out" | awk '{printf "%s=%s ", $3, $4}')(service_status, as expected)"
done

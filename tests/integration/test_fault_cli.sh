#!/usr/bin/env bash
# fcs-fault against a running realtime loop: an injected stuck fault is acknowledged by
# actuator_bank (scheduled at its time; one due now "at once") and shows in the trace; through a
# fail-safe episode the faulty surfaces' health still names their faults; bad parameters exit
# non-zero with the reason; a NaN fault command published straight on the bus is refused by
# actuator_bank, logged with its topic and kind and counted in its fcs/service_status (read off the
# bus by fcs-test-bus-probe watch).
# usage: test_fault_cli.sh DOMAIN
source "$(dirname "$0")/lib.sh"
domain=$1
clean_shm_leftovers
fault=$FCS_BIN_DIR/fcs-fault

# Bad parameters: refused locally, exit 2, with the reason (no bus needed).
expect_refused() {  # reason-pattern args...
  local pattern=$1 rc=0
  shift
  "$fault" inject --domain "$domain" "$@" 2>"$work/bad.err" || rc=$?
  [[ $rc -eq 2 ]] || fail "fcs-fault inject $* exited $rc, expected 2"
  grep -q "$pattern" "$work/bad.err" || fail "fcs-fault inject $*: no '$pattern' in: $(cat "$work/bad.err")"
}
expect_refused "unknown surface" --surface left_wing --type stuck
expect_refused "unknown fault type" --surface left_elevon --type melted
expect_refused "outside the surface's limits" --surface left_elevon --type stuck --angle-deg 80
expect_refused "factor must be in \[0, 1\]" --surface left_elevon --type loss_of_effectiveness --factor 1.5
expect_refused "needs --factor" --surface left_elevon --type loss_of_effectiveness
expect_refused "needs --frequency-hz" --surface left_elevon --type oscillation --amplitude-deg 1
note "bad parameters refused locally with the reason"

# No actuator_bank on the domain: exit 1.
rc=0
"$fault" inject --domain "$domain" --surface left_elevon --type float --timeout-s 1 2>"$work/none.err" || rc=$?
[[ $rc -eq 1 ]] || fail "fcs-fault without a loop exited $rc, expected 1"
grep -q "no actuator_bank answered on domain $domain" "$work/none.err" || fail "no 'no actuator_bank answered': $(cat "$work/none.err")"

scenario=$(short_scenario paper-deadzone 12)
"$FCS_BIN_DIR/fcs-test-bus-probe" watch --domain "$domain" --scenario "$scenario" --duration-s 60 >"$work/watch.out" 2>&1 &
background_pids+=("$!")
launch_background "$work/rt" --scenario "$scenario" --mode realtime --domain "$domain"
"$fault" inject --domain "$domain" --surface left_elevon --type stuck --angle-deg 5 --at-s 3 --timeout-s 10 \
  >"$work/inject.out" 2>&1 || { cat "$work/inject.out" >&2; fail "fcs-fault inject exited non-zero"; }
grep -q "left_elevon: acknowledged: fault command [0-9]*: stuck scheduled at sim time 3 s" "$work/inject.out" ||
  fail "no acknowledgement of the scheduled fault: $(cat "$work/inject.out")"
# A fault due at once is acknowledged as such, not "scheduled at 0.000000 s".
"$fault" inject --domain "$domain" --surface pitch_flap --type bias --bias-deg 0.1 --timeout-s 10 \
  >"$work/inject-now.out" 2>&1 || { cat "$work/inject-now.out" >&2; fail "fcs-fault inject (at once) exited non-zero"; }
# (fcs-fault reports the health it saw last: this acknowledgement or the next step's "fault bias active";
# the bank's log has the acknowledgement itself)
grep -q "pitch_flap: acknowledged" "$work/inject-now.out" || fail "the fault due at once: $(cat "$work/inject-now.out")"
grep -qE "actuator_bank: fault command [0-9]+: bias scheduled at once \(sim time [0-9.]+ s\) on pitch_flap" \
  "$work/rt/actuator_bank.log" || fail "the fault due at once: $(grep "fault command" "$work/rt/actuator_bank.log")"
# Through a fail-safe episode (the allocator frozen until the bank reports it, then resumed) the
# faulty surfaces' health still names their faults: "healthy" it is not.
list_until() {  # PATTERN: fcs-fault list until its output matches (10 s)
  local _
  for _ in $(seq 1 10); do
    "$fault" list --domain "$domain" --timeout-s 5 >"$work/list.out" 2>&1 && grep -qE "$1" "$work/list.out" && return 0
  done
  fail "fcs-fault list never showed '$1': $(cat "$work/list.out")"
}
list_until "^left_elevon +fault=stuck"
allocator=$(cat "$work/rt/allocator.pid")
kill -STOP "$allocator"
list_until "failsafe=1"
kill -CONT "$allocator"
list_until "^left_elevon .*failsafe=0 .*detail=fault stuck active: surface commands returned"
grep -qE "^pitch_flap .*detail=fault bias active: surface commands returned" "$work/list.out" ||
  fail "pitch_flap's health after the fail-safe: $(cat "$work/list.out")"
grep -qE "^right_elevon .*detail=healthy: surface commands returned" "$work/list.out" ||
  fail "right_elevon's health after the fail-safe: $(cat "$work/list.out")"
note "after a fail-safe the faulty surfaces' health still names their faults"
rogue_at_ns=${EPOCHREALTIME/./}000
"$FCS_BIN_DIR/fcs-test-bus-probe" rogue-fault --domain "$domain" --scenario "$scenario" --duration-s 5 >"$work/rogue.out" ||
  fail "the rogue fault publisher failed"
"$fault" list --domain "$domain" --timeout-s 5 >"$work/list.out" || fail "fcs-fault list exited non-zero"
cat "$work/list.out"
[[ $(grep -c 'fault=' "$work/list.out") -eq 5 ]] || fail "fcs-fault list did not show five surfaces"
wait "$launch_pid" || { cat "$work/rt.err" >&2; fail "launch.sh exited non-zero"; }

# The trace: gamma_left_elevon = 5 deg from ~3 s on. In realtime the plant integrates the latest
# surface state it has, which lags under load: the first row at 5 deg lies in [3, 4) s, and every
# row after it stays there.
awk -F, -v want="$(awk 'BEGIN { printf "%.12f", 5 * 3.14159265358979323846 / 180 }')" '
  NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "gamma_left_elevon_rad") c = i; next }
  { d = $c - want; if (d < 0) d = -d; at = d < 1e-12 }
  at && first == "" { first = $2 }
  first != "" { n++; if (!at) bad++ }
  END {
    if (!c || first == "" || first < 3.0 || first >= 4.0 || bad || n < 100) {
      printf "gamma_left_elevon: first at 5 deg at t = %s s, %d of %d rows after it elsewhere\n", first, bad, n; exit 1
    }
    printf "gamma_left_elevon at 5 deg from t = %s s on (%d rows)\n", first, n
  }
' "$work/rt/trace.csv" || fail "the stuck fault does not show in trace.csv"
note "stuck at 5 deg from ~3 s in trace.csv"

# The refusal is logged naming topic and kind, and counted: actuator_bank's rejections on
# fcs/service_status rise after the rogue command (statuses received before it against the last one).
grep -q "rejected fcs/fault_command sample (non_finite)" "$work/rt/actuator_bank.log" ||
  fail "actuator_bank did not log the refusal of the NaN fault command"
read -r before after < <(awk -v t="$rogue_at_ns" '
  $1 == "service_status" && $2 == "actuator_bank" {
    for (i = 3; i <= NF; ++i) { if ($i ~ /^rejected=/) r = substr($i, 10) + 0; if ($i ~ /^recv_wall_ns=/) at = substr($i, 14) + 0 }
    if (at < t) before = r
    last = r
  }
  END { print before + 0, last + 0 }' "$work/watch.out")
((after >= before + 1)) ||
  fail "actuator_bank's service_status counts $before rejections before the rogue command and $after at the end"
note "NaN fault command refused by actuator_bank: logged, and counted on fcs/service_status ($before -> $after)"

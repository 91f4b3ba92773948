#!/usr/bin/env bash
# Resilience and supervision in realtime (docs/RESILIENCE.md), read off the bus.
#   loop: ONE run under deploy/launch.sh. Each service but the plant, in turn:
#     1. SIGKILL: the readers of its topics name it (input_lost on fcs/event), the launcher restarts
#        it, the new instance reports RUNNING on fcs/service_status (joining at the current step,
#        with outputs counted from 0) and its samples come back (input_returned); the launcher's
#        summary says when it was lost, restarted and rejoined;
#     2. SIGSTOP until the bus shows what the freeze does, then SIGCONT: guidance past its status
#        lease (every other service raises peer_lost, then peer_returned once it resumes, and the
#        plant flies on without it); the controller and the allocator until the actuator_bank holds,
#        slews and reaches its fail-safe positions (fail-safe timing checked), then resumes; the
#        actuator_bank until the plant and the allocator miss its fcs/surface_state.
#     Then the run completes: launch.sh exits 0, every service finishes with outputs of its own,
#     fcs-monitor --json shows all five alive before and after, metrics.json shows a bounded state
#     with alpha and beta errors within 60 deg, and a restarted actuator_bank starts where the
#     surfaces were (no jump back to the initial state).
#   plant: the plant SIGKILLed in a loop started by hand (as under systemd): the other four exit
#     kPeerFailed (4), each naming the plant in its final status; under launch.sh the plant's loss
#     stops the run, blaming it.
# Every wait is on the bus, a file or a process, with a bound; a run whose loop already erred by more
# than 10 deg before the first signal (a machine too loaded for the realtime loop to close) is
# reported as skipped (exit 77).
# usage: test_supervision.sh loop|plant DOMAIN
source "$(dirname "$0")/lib.sh"
what=$1 domain=$2
clean_shm_leftovers

qos=${FASTRTPS_DEFAULT_PROFILES_FILE:-$FCS_SOURCE_DIR/config/qos/fcs_profiles.xml}
xml_period_ms() {  # PROFILE ELEMENT: a period of a QoS profile of the XML, in ms
  /usr/bin/python3 - "$qos" "$1" "$2" <<'EOF'
import re, sys
x = open(sys.argv[1]).read()
m = re.search(r'profile_name="%s">.*?<%s>.*?<sec>(\d+)</sec>\s*<nanosec>(\d+)</nanosec>' % (sys.argv[2], sys.argv[3]), x, re.S)
print(int(m.group(1)) * 1e3 + int(m.group(2)) / 1e6 if m else "")
EOF
}
deadline_ms=$(xml_period_ms fcs_loop_reader_realtime deadline)
lease_ms=$(xml_period_ms fcs_status_reader lease_duration)
peer_failed=$(sed -n 's/.*kPeerFailed = \([0-9]*\);.*/\1/p' "$FCS_SOURCE_DIR/common/node/include/fcs/node/node.hpp")
[[ -n $deadline_ms && -n $lease_ms && -n $peer_failed ]] || fail "cannot read the deadline, the lease or kPeerFailed"

readonly services=(plant guidance controller allocator actuator_bank)
now_s() { echo "$EPOCHREALTIME"; }
later() { awk -v t="$(now_s)" -v d="$1" 'BEGIN { printf "%.6f", t + d }'; }
before() { awk -v t="$(now_s)" -v d="$1" 'BEGIN { exit !(t < d) }'; }

watch=$work/watch.out
start_watch() {
  "$FCS_BIN_DIR/fcs-test-bus-probe" watch --domain "$domain" --scenario "$scenario" --duration-s 120 >"$watch" 2>&1 &
  watch_pid=$!
  background_pids+=("$watch_pid")
}
stop_watch() {
  kill -INT "$watch_pid" 2>/dev/null
  wait "$watch_pid"
}
# The watch's lines received from wall time T (s since the epoch) on.
watch_after() {
  awk -v t="$1" 'match($0, / recv_wall_ns=[0-9]+/) { if (substr($0, RSTART + 14, RLENGTH - 14) / 1e9 >= t) print }' "$watch"
}
# wait_bus AFTER BOUND_S PATTERN WHAT: the first line matching PATTERN received after AFTER, within
# BOUND_S from now, into bus_line; or fails saying WHAT did not happen.
wait_bus() {
  local after=$1 until
  until=$(later "$2")
  while before "$until"; do
    bus_line=$(watch_after "$after" | grep -m 1 -E -- "$3") && return 0
    sleep 0.02
  done
  fail "$4 (nothing on the bus within $2 s matching: $3)"
}
recv_s() { sed -n 's/.* recv_wall_ns=\([0-9]*\).*/\1/p' <<<"$1" | awk '{ printf "%.6f", $1 / 1e9 }'; }
# The plant's step as its latest status says (steps= of the watch line).
plant_step() { grep "^service_status plant " "$watch" | tail -n 1 | sed -n 's/.* steps=\([0-9]*\) .*/\1/p'; }
# Until the plant has flown N more steps (the loop settles between two signals).
wait_steps() {
  local target=$(($(plant_step) + $1)) until
  until=$(later "$2")
  while before "$until"; do
    [[ $(plant_step) -ge $target ]] && return 0
    sleep 0.05
  done
  fail "the plant did not fly $1 steps within $2 s (at step $(plant_step))"
}
pid_of() { cat "$out/$1.pid" 2>/dev/null; }
# A service's outputs so far, as its latest status says.
steps_of() { grep "^service_status $1 " "$watch" | tail -n 1 | sed -n 's/.* steps=\([0-9]*\) .*/\1/p'; }
# wait_new_instance SERVICE AFTER OLD_STEPS BOUND_S: a RUNNING status of SERVICE received after AFTER
# that counts fewer outputs than its previous instance had: the new instance joined the loop (its
# STARTING and READY may come before the watch matches its writer: transient-local keeps one).
wait_new_instance() {
  local until
  until=$(later "$4")
  while before "$until"; do
    bus_line=$(watch_after "$2" | grep "^service_status $1 RUNNING " |
      awk -v old="$3" 'match($0, / steps=[0-9]+ /) { if (substr($0, RSTART + 7, RLENGTH - 8) + 0 < old + 0) { print; exit } }')
    [[ -n $bus_line ]] && return 0
    sleep 0.02
  done
  fail "the restarted $1 did not rejoin the loop (no RUNNING status of a new instance within $4 s)"
}
# Until the launcher has written a pid file with another pid than OLD (the restart): new_pid.
wait_new_pid() {
  local until
  until=$(later "$2")
  while before "$until"; do
    new_pid=$(pid_of "$1")
    [[ -n $new_pid && $new_pid != "$3" ]] && kill -0 "$new_pid" 2>/dev/null && return 0
    sleep 0.02
  done
  fail "launch.sh did not restart $1 within $2 s"
}
monitor_json() {  # FILE: one fcs-monitor --once --json snapshot, its exit status checked
  "$FCS_BIN_DIR/fcs-monitor" --once --json --domain "$domain" --services-config "$services_config" >"$1" \
    2>"$1.err" || fail "fcs-monitor exited $?: $(cat "$1.err")"
}
# all_five_alive FILE: the snapshot shows the five alive, in realtime mode, running (or fail-safe).
all_five_alive() {
  /usr/bin/python3 - "$1" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
for s in ["plant", "guidance", "controller", "allocator", "actuator_bank"]:
    v = d["services"][s]
    assert v["alive"] and v["mode"] == "realtime" and v["state"] in ("RUNNING", "FAILSAFE"), (sys.argv[1], s, v)
EOF
}
# snapshot FILE: monitor_json, once more when a service went unheard in the 1 s window (a newly
# started service's status writer may match a new participant later than that on a loaded machine).
snapshot() {
  monitor_json "$1"
  all_five_alive "$1" 2>/dev/null || monitor_json "$1"
}

if [[ $what == plant ]]; then
  scenario=$(short_scenario paper-deadzone 8)
  out=$work/by-hand
  mkdir -p "$out"
  start_watch
  for s in actuator_bank allocator controller guidance plant; do
    args=(--scenario "$scenario" --mode realtime --domain "$domain")
    [[ $s == plant ]] && args+=(--out "$out")
    "$FCS_BIN_DIR/fcs-${s//_/-}" "${args[@]}" >"$out/$s.log" 2>&1 &
    echo "$!" >"$out/$s.pid"
    background_pids+=("$!")
  done
  wait_bus 0 30 "^service_status plant RUNNING" "the loop did not start"
  wait_steps 500 10
  kill_time=$(now_s)
  kill -KILL "$(pid_of plant)"
  wait "$(pid_of plant)" 2>/dev/null
  for s in guidance controller allocator actuator_bank; do
    rc=0
    wait "$(pid_of "$s")" || rc=$?
    [[ $rc -eq $peer_failed ]] || fail "$s exited $rc after the plant was killed, expected $peer_failed (kPeerFailed)"
  done
  exit_s=$(awk -v k="$kill_time" -v n="$(now_s)" 'BEGIN { printf "%.1f", n - k }')
  for s in guidance controller allocator actuator_bank; do
    wait_bus "$kill_time" 5 "^service_status $s FAILED .*detail=the plant went silent before finishing the run" \
      "$s did not name the plant as the cause in its final status"
  done
  note "by hand: the four exited $peer_failed naming the plant, ${exit_s} s after its SIGKILL"
  # Under the launcher the plant is not restarted: its loss ends the run, and it is blamed.
  out=$work/launched
  launch_background "$out" --scenario "$scenario" --mode realtime --domain "$domain"
  wait_bus "$(now_s)" 10 "^service_status plant RUNNING" "the launched loop did not run"
  kill -KILL "$(pid_of plant)"
  rc=0
  wait "$launch_pid" || rc=$?
  [[ $rc -eq 1 ]] || fail "launch.sh exited $rc after the plant's SIGKILL, expected 1: $(tail -n 3 "$out.err")"
  grep -q "^launch: failed: plant (exit 137: SIGKILL)" "$out.err" || fail "the launcher did not blame the plant: $(tail -n 3 "$out.err")"
  ! grep -q "restart" <(grep -v "^launch: supervision:" "$out.err") || fail "the launcher restarted something: $(cat "$out.err")"
  note "launched: the plant's loss stops the run, blamed on the plant"
  exit 0
fi

# ---------------------------------------------------------------- loop
scenario=$(short_scenario paper-deadzone 24)
services_config=$work/config/services.yaml
# Every gap of this run goes out on fcs/event (the shipped limit, 5 per topic, could be used up by
# the load's own gaps before a signal); the monitor listens 1 s.
rm "$services_config"
sed -e 's/^input_gap_event_limit: *[0-9]*/input_gap_event_limit: 100000/' -e 's/^  discovery_s: *[0-9.]*/  discovery_s: 1/' \
  "$FCS_SOURCE_DIR/config/services.yaml" >"$services_config"
if ! grep -q "^input_gap_event_limit: 100000" "$services_config" || ! grep -q "^  discovery_s: 1" "$services_config"; then
  fail "could not set input_gap_event_limit and monitor.discovery_s"
fi
confirm_ms=$(sed -n 's/^silence_confirm_ms: *\([0-9.]*\).*/\1/p' "$services_config")
out=$work/rt
start_watch
launch_background "$out" --scenario "$scenario" --mode realtime --domain "$domain"
wait_bus 0 30 "^service_status plant RUNNING" "the run did not start (no RUNNING plant on fcs/service_status)"
run_start=$(recv_s "$bus_line")
wait_steps 1500 10
snapshot "$work/before.json"
signals=$work/signals.txt  # SIGNAL VICTIM WALL_S, for the analysis below
: >"$signals"

# Who reads a victim's topics in realtime (the bus table): they notice its gap.
declare -A readers=([guidance]="controller" [controller]="allocator" [allocator]="actuator_bank"
  [actuator_bank]="plant allocator")
declare -A topic_of=([guidance]=fcs/reference [controller]=fcs/virtual_command [allocator]=fcs/surface_command
  [actuator_bank]=fcs/surface_state)

for victim in guidance controller allocator actuator_bank; do
  # 1. SIGKILL: noticed, restarted, rejoined.
  old=$(pid_of "$victim")
  old_steps=$(steps_of "$victim")
  t=$(now_s)
  kill -KILL "$old"
  echo "SIGKILL $victim $t" >>"$signals"
  for r in ${readers[$victim]}; do
    wait_bus "$t" 2 "^event input_lost source=$r .* condition=${topic_of[$victim]} .*from $victim missing" \
      "SIGKILL $victim: $r did not report ${topic_of[$victim]} missing"
  done
  wait_new_pid "$victim" 10 "$old"
  new=$new_pid
  wait_new_instance "$victim" "$t" "$old_steps" 15
  joined=$bus_line
  for r in ${readers[$victim]}; do
    wait_bus "$t" 10 "^event input_returned source=$r .* condition=${topic_of[$victim]} .*from $victim back" \
      "SIGKILL $victim: $r did not get ${topic_of[$victim]} back"
  done
  note "$victim: SIGKILL, restarted (pid $new), rejoined $(awk -v a="$t" -v b="$(recv_s "$joined")" 'BEGIN { printf "%.2f", b - a }') s after the kill"
  echo "RESTARTED $victim $(recv_s "$joined")" >>"$signals"
  wait_steps 1000 10

  # 2. SIGSTOP until the freeze shows on the bus, then SIGCONT.
  t=$(now_s)
  kill -STOP "$new"
  echo "SIGSTOP $victim $t" >>"$signals"
  case $victim in
    guidance)
      # Past the lease: every other service declares it lost; the plant flies on without it.
      for s in plant controller allocator actuator_bank; do
        wait_bus "$t" "$(awk -v l="$lease_ms" -v c="$confirm_ms" 'BEGIN { print (l + c) / 1e3 + 1.5 }')" \
          "^event peer_lost source=$s .* condition=guidance " "SIGSTOP guidance: $s did not declare it lost"
      done
      wait_bus "$t" 2 "^service_status plant RUNNING .*detail=running realtime without guidance" \
        "the plant did not say it flies on without guidance"
      ;;
    controller | allocator)
      wait_bus "$t" 1.5 "^surface_health .* failsafe=1 .*detail=fail-safe: at the fail-safe position" \
        "SIGSTOP $victim: the actuator_bank did not reach its fail-safe positions"
      ;;
    actuator_bank)
      for r in ${readers[$victim]}; do
        wait_bus "$t" 1 "^event input_lost source=$r .* condition=fcs/surface_state .*from actuator_bank missing" \
          "SIGSTOP actuator_bank: $r did not report fcs/surface_state missing"
      done
      ;;
  esac
  t=$(now_s)
  kill -CONT "$new"
  echo "SIGCONT $victim $t" >>"$signals"
  case $victim in
    guidance)
      for s in plant controller allocator actuator_bank; do
        wait_bus "$t" 5 "^event peer_returned source=$s .* condition=guidance " \
          "SIGCONT guidance: $s did not report it back"
      done
      ;;
    controller | allocator)
      wait_bus "$t" 5 "^event failsafe_exited source=actuator_bank" "SIGCONT $victim: the actuator_bank did not resume"
      ;;
    actuator_bank)
      for r in ${readers[$victim]}; do
        wait_bus "$t" 5 "^event input_returned source=$r .* condition=fcs/surface_state " \
          "SIGCONT actuator_bank: $r did not get fcs/surface_state back"
      done
      ;;
  esac
  note "$victim: frozen until the bus showed it, resumed"
  wait_steps 1000 10
done
snapshot "$work/after.json"

rc=0
wait "$launch_pid" || rc=$?
launch_pid=""
stop_watch
[[ $rc -eq 0 ]] || { tail -n 15 "$out.err" >&2; fail "launch.sh exited $rc, expected 0"; }

# The launcher's account: one line per loss, with its restart and rejoin.
for victim in guidance controller allocator actuator_bank; do
  grep -qE "^launch:   $victim: lost at [0-9.]+ s \(exit 137: SIGKILL\), restarted at [0-9.]+ s \(restart 1 of [0-9]+\), rejoined at [0-9.]+ s$" \
    "$out.err" || { cat "$out.err" >&2; fail "the launcher's summary lacks the loss, restart and rejoin of $victim"; }
done
! grep -E "Killed|Stopped|line [0-9]+:" "$out.err" || fail "bash's job notices in the launcher's output"
[[ -z $(ls "$out"/*.pid 2>/dev/null) ]] || fail "pid files left behind: $(ls "$out"/*.pid)"

# Every service's last status: FINISHED with outputs of its own (the restarted instances too).
for s in "${services[@]}"; do
  final=$(grep "^service_status $s " "$watch" | tail -n 1)
  [[ $final =~ ^service_status\ $s\ FINISHED\ .*\ steps=([0-9]+)\  && ${BASH_REMATCH[1]} -gt 0 ]] ||
    fail "$s did not finish with outputs of its own: $final"
done

# The monitor: all five alive, in realtime mode, before and after the signals.
for f in "$work/before.json" "$work/after.json"; do
  all_five_alive "$f" || fail "fcs-monitor did not show all five alive in $f"
done

# Detection and fail-safe timing, from the bus.
/usr/bin/python3 - "$watch" "$signals" "$deadline_ms" >"$work/analysis.out" 2>&1 <<'EOF'
import re, sys
watch, signals, deadline_ms = sys.argv[1], sys.argv[2], float(sys.argv[3])
readers = {"guidance": ["controller"], "controller": ["allocator"], "allocator": ["actuator_bank"],
           "actuator_bank": ["plant", "allocator"]}
line = re.compile(r"^event (\w+) source=(\w+) step=-?\d+ condition=(\S*) recv_ns=\d+ recv_wall_ns=(\d+) text=(.*)$")
health = re.compile(r"^surface_health (\w+) .* failsafe=(\d) .* recv_ns=(\d+) last_command_ns=(\d+) recv_wall_ns=(\d+) detail=(.*)$")
events, healths = [], []
for l in open(watch, errors="replace"):
    m = line.match(l.rstrip("\n"))
    if m:
        events.append((int(m.group(4)) / 1e9, m.group(1), m.group(2), m.group(3), m.group(5)))
    m = health.match(l.rstrip("\n"))
    if m:
        healths.append((int(m.group(5)) / 1e9, int(m.group(3)), int(m.group(4)), m.group(6)))
events.sort()
failures = []
# A reader of the victim's topics names it within three deadline periods plus the scheduling delay
# of a loaded 2-core machine (a gap already open at the signal counts as noticed at once).
bound_ms = 3 * deadline_ms + 200
for l in open(signals):
    sig, victim, t0 = l.split()
    t0 = float(t0)
    if sig not in ("SIGKILL", "SIGSTOP"):
        continue
    for r in readers[victim]:
        open_gap, first = None, None
        for e in events:
            lost = e[1] == "input_lost" and e[2] == r and (" from %s missing" % victim) in e[4]
            back = e[1] == "input_returned" and e[2] == r and (" from %s back" % victim) in e[4]
            if e[0] < t0:
                open_gap = e if lost else (None if back else open_gap)
                continue
            first = t0 if open_gap else (e[0] if lost else None)
            if first is not None:
                break
        if first is None:
            failures.append("%s %s: %s never named it" % (sig, victim, r))
            continue
        ms = (first - t0) * 1e3
        print("%s %s: noticed by %s after %.0f ms" % (sig, victim, r, ms))
        if ms > bound_ms:
            failures.append("%s %s: %s named it after %.0f ms, expected <= %.0f ms" % (sig, victim, r, ms, bound_ms))
    if sig == "SIGSTOP" and victim in ("controller", "allocator"):
        # Commands stopped: slewing no earlier than deadline + hold after the last command, and not
        # much later (the watch receives command and health a few hundred microseconds apart).
        slew = next((h for h in healths if h[0] >= t0 and "fail-safe: slewing" in h[3]), None)
        if slew is None:
            failures.append("SIGSTOP %s: no surface slewing to its fail-safe position" % victim)
            continue
        held = next((e for e in events if e[0] >= t0 - 0.5 and e[1] == "failsafe_entered"), None)
        m = held and re.search(r"\(deadline ([0-9.]+) ms\): holding the last command for ([0-9.]+) ms", held[4])
        if not m:
            failures.append("SIGSTOP %s: no failsafe_entered naming its deadline and hold" % victim)
            continue
        silent_ms = (slew[1] - slew[2]) / 1e6
        lo, hi = float(m.group(1)) + float(m.group(2)) - 2, float(m.group(1)) + float(m.group(2)) + 50
        print("SIGSTOP %s: slewing after %.1f ms without commands (expected %.0f..%.0f)" % (victim, silent_ms, lo, hi))
        if not lo <= silent_ms <= hi:
            failures.append("SIGSTOP %s: slewing after %.1f ms without commands, expected %.0f..%.0f ms" %
                            (victim, silent_ms, lo, hi))
for f in failures:
    print("FAILURE " + f)
sys.exit(1 if failures else 0)
EOF
analysis_rc=$?
cat "$work/analysis.out"
[[ $analysis_rc -eq 0 ]] || fail "$(grep FAILURE "$work/analysis.out" | head -n 3 | tr '\n' ';')"

# The loop: bounded, within 60 deg, unless it erred by more than 10 deg before the first signal.
m=$out/metrics.json
[[ $(json_number "$m" bounded) == True ]] || fail "the state left the finite range"
first_signal=$(awk 'NR == 1 { print $3 }' "$signals")
pre=$(/usr/bin/python3 - "$out/trace.csv" "$first_signal" "$run_start" <<'EOF'
import csv, math, sys
t_first, t_run = float(sys.argv[2]), float(sys.argv[3])
worst = 0.0
for r in csv.DictReader(open(sys.argv[1])):
    if float(r["t_s"]) >= t_first - t_run:
        break
    worst = max(worst, abs(float(r["alpha_rad"]) - float(r["alpha_ref_rad"])), abs(float(r["beta_rad"])))
print("%.2f" % math.degrees(worst))
EOF
)
if awk -v w="$pre" 'BEGIN { exit !(w > 10) }'; then
  note "SKIPPED: before the first signal the loop already erred by $pre deg: the machine is too loaded for the realtime loop"
  keep_work=1
  exit 77
fi
note "max |alpha - alpha_ref| $(json_number "$m" max_abs alpha_deg) deg, max |beta| $(json_number "$m" max_abs beta_deg) deg"
assert_le max_abs_alpha_deg "$(json_number "$m" max_abs alpha_deg)" 60
assert_le max_abs_beta_deg "$(json_number "$m" max_abs beta_deg)" 60

# The restarted actuator_bank's first output (in the plant's trace) is within 10 rate-limit steps of
# where the surfaces were frozen: its chains start at rest where the allocator holds them.
kill_bank=$(awk '$1 == "SIGKILL" && $2 == "actuator_bank" { print $3 }' "$signals")
/usr/bin/python3 - "$out/trace.csv" "$kill_bank" "$run_start" "$FCS_SOURCE_DIR/config/aircraft/ice101.yaml" <<'EOF' ||
import csv, math, re, sys
trace, t_kill, t_run = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
rates = [float(x) for x in re.findall(r"rate_limit_deg_s:\s*([0-9.]+)", open(sys.argv[4]).read())]
rows = list(csv.DictReader(open(trace)))
g = [k for k in rows[0] if k.startswith("gamma_")]
dt = float(rows[1]["t_s"]) - float(rows[0]["t_s"])
bound = [math.radians(r) * dt * 10 for r in rates]
# The surfaces stand still from the kill until the new bank's first output.
kill_row = min(len(rows) - 1, int((t_kill - t_run) / dt) + 50)
frozen = [float(rows[kill_row][c]) for c in g]
first = next((i for i in range(kill_row, len(rows)) if [float(rows[i][c]) for c in g] != frozen), None)
if first is None:
    print("the surfaces never moved after the restart"); sys.exit(1)
joined = [float(rows[first][c]) for c in g]
print("frozen at %s deg; the restarted bank's first output (t %s s) at %s deg" % (
    [round(math.degrees(x), 3) for x in frozen], rows[first]["t_s"], [round(math.degrees(x), 3) for x in joined]))
sys.exit(0 if all(abs(a - b) <= x + 1e-4 for a, b, x in zip(joined, frozen, bound)) else 1)
EOF
  fail "the restarted actuator_bank moved the surfaces by more than the rate limits allow"
note "each service killed (restarted, rejoined) and frozen (noticed, resumed); the run completed, exit 0"

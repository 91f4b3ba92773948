#!/usr/bin/env bash
# Resilience in realtime mode (docs/RESILIENCE.md): one service of a running loop is
#   1. killed (SIGKILL) mid-run, then restarted (guidance 2.5 s later, past the 2 s service_status
#      lease; the controller, the allocator and the actuator_bank 1 s later);
#   2. the restarted instance is frozen (SIGSTOP) for 1 s, then resumed (SIGCONT).
# Each time the services that read its topics name it within three deadline periods of the loop
# topics (the gap watch: "<topic> from <victim> missing"); after a kill past the lease every other
# one within the liveliness lease ("<victim> service_status liveliness lapsed"); nothing else exits; the actuator_bank fails safe when commands stop
# (allocator or controller lost) and follows them again; the restarted service joins at the current
# step and the run completes (every service exits 0, the restarted one included). A restarted
# actuator_bank starts from where the surfaces were (no jump back to the initial state).
# The plant killed ends the run: the others exit kPeerFailed naming the plant.
# What the services noticed is read off the bus by the watch probe (fcs/event: input_lost and
# peer_lost with their reception times, fail-safe events; fcs/service_status; fcs/surface_health),
# and what the loop did from the plant's trace.csv and metrics.json; no service log is read.
# usage: test_kill_restart.sh guidance|controller|allocator|actuator_bank|plant DOMAIN
source "$(dirname "$0")/lib.sh"
victim=$1 domain=$2
clean_shm_leftovers

readonly services=(plant guidance controller allocator actuator_bank)
readonly kill_at_s=7.5      # in the run (s after step 0): during the alpha and p reference steps
restart_at_s=10.0           # dead 2.5 s: past the 2 s liveliness lease and its confirmation
# Without the controller, the allocator or the actuator_bank the unstable airframe flies open loop
# (surfaces at their fail-safe positions, or frozen where a dead bank left them): those are dead
# 1 s, shorter than the lease, so only the readers of their topics notice (the liveliness path is
# shown by guidance, whose loss the loop flies through, and by the plant).
[[ $1 != guidance ]] && restart_at_s=8.5
readonly restart_at_s
readonly stop_at_s=12.5     # the restarted instance frozen for 1 s: a hang shorter than the lease,
readonly cont_at_s=13.5     # which only the readers of its topics can notice (its gaps)
readonly run_duration_s=17
readonly plant_kill_at_s=3.0
readonly max_pre_error_deg=10  # before the first signal: the paper run's realtime error is a few degrees
readonly max_error_deg=60   # alpha and beta errors through both outages (fail-safe included); a departed
                            # loop runs to hundreds of degrees

qos=${FASTRTPS_DEFAULT_PROFILES_FILE:-$FCS_SOURCE_DIR/config/qos/fcs_profiles.xml}
# The realtime loop reader's deadline and the status lease, from the QoS file the services load.
deadline_ms=$(/usr/bin/python3 - "$qos" <<'EOF'
import re, sys
x = open(sys.argv[1]).read()
m = re.search(r'<data_reader profile_name="fcs_loop_reader_realtime">.*?<deadline>\s*<period>\s*<sec>(\d+)</sec>\s*<nanosec>(\d+)</nanosec>', x, re.S)
print(int(m.group(1)) * 1e3 + int(m.group(2)) / 1e6)
EOF
)
lease_ms=$(/usr/bin/python3 - "$qos" <<'EOF'
import re, sys
x = open(sys.argv[1]).read()
m = re.search(r'<data_reader profile_name="fcs_status_reader">.*?<lease_duration>\s*<sec>(\d+)</sec>\s*<nanosec>(\d+)</nanosec>', x, re.S)
print(int(m.group(1)) * 1e3 + int(m.group(2)) / 1e6)
EOF
)
peer_failed=$(sed -n 's/.*kPeerFailed = \([0-9]*\);.*/\1/p' "$FCS_SOURCE_DIR/common/core/include/fcs/node/node.hpp")
# A lapsed lease is a loss once it stays lapsed this long (peer_lost is raised then).
confirm_ms=$(sed -n 's/^silence_confirm_ms: *\([0-9.]*\).*/\1/p' "$FCS_SOURCE_DIR/config/services.yaml")
[[ -n $deadline_ms && -n $lease_ms && -n $peer_failed && -n $confirm_ms ]] ||
  fail "cannot read the deadline, the lease, kPeerFailed or silence_confirm_ms"
# Liveliness: lost after the lease; a loaded machine adds scheduling delay on top.
readonly lease_margin_ms=1000

scenario=$(short_scenario paper-deadzone "$run_duration_s")
out=$work/rt
mkdir -p "$out"
declare -A pid_of
binary_of() { echo "$FCS_BIN_DIR/fcs-${1//_/-}"; }
# start NAME LOG: one service, realtime, on our domain.
start() {
  local args=(--scenario "$scenario" --mode realtime --domain "$domain")
  [[ $1 == plant ]] && args+=(--out "$out")
  "$(binary_of "$1")" "${args[@]}" >"$2" 2>&1 &
  pid_of[$1]=$!
  background_pids+=("$!")
}
# The signal times: bash's own clock (no fork between reading it and sending the signal).
now_s() { echo "$EPOCHREALTIME"; }
# sleep_until T: until run start + T seconds.
sleep_until() {
  local left
  left=$(awk -v s="$run_start" -v t="$1" -v n="$(now_s)" 'BEGIN { d = s + t - n; print (d > 0 ? d : 0) }')
  sleep "$left"
}
alive() { kill -0 "${pid_of[$1]}" 2>/dev/null; }

watch=$work/watch.out
"$FCS_BIN_DIR/fcs-test-bus-probe" watch --domain "$domain" --scenario "$scenario" --duration-s 90 >"$watch" 2>&1 &
watch_pid=$!
background_pids+=("$watch_pid")
for s in actuator_bank allocator controller guidance plant; do start "$s" "$out/$s.log"; done
for _ in $(seq 1 600); do  # 30 s
  grep -q "^service_status plant RUNNING" "$watch" 2>/dev/null && break
  for s in "${services[@]}"; do alive "$s" || fail "$s exited at startup: $(tail -n 1 "$out/$s.log")"; done
  sleep 0.05
done
grep -q "^service_status plant RUNNING" "$watch" || fail "the run did not start (no RUNNING plant on fcs/service_status)"
# The run's clock: when the plant's RUNNING status came in (this script may be scheduled late on a
# loaded machine).
run_start=$(sed -n 's/^service_status plant RUNNING .* recv_wall_ns=\([0-9]*\) .*/\1/p' "$watch" | head -n 1 |
  awk '{ printf "%.6f", $1 / 1e9 }')
# The watch's lines from wall time T (s since the epoch) on.
watch_after() {
  awk -v t="$1" 'match($0, / recv_wall_ns=[0-9]+/) { if (substr($0, RSTART + 14, RLENGTH - 14) / 1e9 >= t - 0.001) print }' "$watch"
}
stop_watch() {
  sleep 0.3  # the last statuses and events on their way
  kill -INT "$watch_pid" 2>/dev/null
  wait "$watch_pid"
}
others=()
for s in "${services[@]}"; do [[ $s == "$victim" ]] || others+=("$s"); done

# ---- the plant killed: the run ends, the others fail cleanly naming it ----
if [[ $victim == plant ]]; then
  sleep_until "$plant_kill_at_s"
  kill_time=$EPOCHREALTIME
  kill -KILL "${pid_of[plant]}"
  wait "${pid_of[plant]}" 2>/dev/null
  for s in "${others[@]}"; do
    wait "${pid_of[$s]}"
    rc=$?
    [[ $rc -eq $peer_failed ]] || fail "$s exited $rc after the plant was killed, expected $peer_failed (kPeerFailed)"
  done
  stop_watch
  for s in "${others[@]}"; do
    grep -q "^service_status $s FAILED .*detail=the plant went silent before finishing the run" "$watch" ||
      fail "$s did not name the plant as the cause in its final status"
  done
  exit_s=$(awk -v k="$kill_time" -v n="$(now_s)" 'BEGIN { print n - k }')
  note "all four exited $peer_failed naming the plant, ${exit_s} s after the kill"
else
  # ---- 1. SIGKILL, then restart ----
  sleep_until "$kill_at_s"
  kill_time=$EPOCHREALTIME
  kill -KILL "${pid_of[$victim]}"
  wait "${pid_of[$victim]}" 2>/dev/null
  sleep_until "$restart_at_s"
  for s in "${others[@]}"; do alive "$s" || fail "$s exited while $victim was dead (see $out/$s.log)"; done
  restart_time=$(now_s)
  start "$victim" "$out/$victim.2.log"
  # ---- 2. SIGSTOP, then SIGCONT ----
  sleep_until "$stop_at_s"
  watch_after "$restart_time" | grep "^service_status $victim RUNNING" >/dev/null ||
    fail "the restarted $victim did not join the loop (no RUNNING status; see $out/$victim.2.log)"
  stop_time=$EPOCHREALTIME
  kill -STOP "${pid_of[$victim]}"
  sleep_until "$cont_at_s"
  for s in "${others[@]}"; do alive "$s" || fail "$s exited while $victim was frozen (see $out/$s.log)"; done
  cont_time=$(now_s)
  kill -CONT "${pid_of[$victim]}"
  for s in "${services[@]}"; do
    wait "${pid_of[$s]}"
    rc=$?
    [[ $rc -eq 0 ]] || { tail -n 5 "$out/$s.log" "$out/$victim.2.log" >&2; fail "$s exited $rc, expected 0"; }
  done
  stop_watch
  [[ -s $out/metrics.json ]] || fail "no metrics.json: the loop did not complete"
  [[ $(json_number "$out/metrics.json" bounded) == True ]] || fail "the state left the finite range"
  # A loop that was already failing before the first signal (a machine so loaded that the realtime
  # loop cannot close: loop latency p99 of hundreds of ms) says nothing about resilience: skipped
  # (exit 77, ctest SKIP_RETURN_CODE), with the numbers.
  pre=$(/usr/bin/python3 - "$out/trace.csv" "$kill_time" "$run_start" <<'EOF'
import csv, math, sys
t_kill, t_run = float(sys.argv[2]), float(sys.argv[3])
worst = 0.0
for r in csv.DictReader(open(sys.argv[1])):
    if float(r["t_s"]) >= t_kill - t_run:
        break
    worst = max(worst, abs(float(r["alpha_rad"]) - float(r["alpha_ref_rad"])), abs(float(r["beta_rad"])))
print("%.2f" % math.degrees(worst))
EOF
)
  if awk -v w="$pre" -v m="$max_pre_error_deg" 'BEGIN { exit !(w > m) }'; then
    note "SKIPPED: before the kill the loop already erred by ${pre} deg (> ${max_pre_error_deg}): the machine is too loaded for the realtime loop to close"
    keep_work=1
    exit 77
  fi
  # The loop kept the aircraft: a loop that lost control for good departs (the open loop is unstable,
  # beta and p run away within seconds, see test_realtime_tracks.sh).
  max_alpha=$(json_number "$out/metrics.json" max_abs alpha_deg)
  max_beta=$(json_number "$out/metrics.json" max_abs beta_deg)
  note "max |alpha - alpha_ref| ${max_alpha} deg, max |beta| ${max_beta} deg, rms alpha $(json_number "$out/metrics.json" rms alpha_deg) deg"
  # Not with the actuator_bank lost: the surfaces then stay where it left them (no drive), and the
  # unstable airframe flies 2.5 s open loop with them -- it departs if they were far from trim.
  if [[ $victim != actuator_bank ]]; then
    assert_le max_abs_alpha_deg "$max_alpha" "$max_error_deg"
    assert_le max_abs_beta_deg "$max_beta" "$max_error_deg"
  fi
fi

# ---- detection times, from fcs/event ----
dead_s=$(awk -v k="$kill_at_s" -v r="$restart_at_s" 'BEGIN { print r - k }')
dead_past_lease=$(awk -v d="$dead_s" -v l="$lease_ms" 'BEGIN { print (d * 1e3 > l + 300) ? 1 : 0 }')
[[ $victim == plant ]] && dead_past_lease=1
/usr/bin/python3 - "$watch" "$victim" "$deadline_ms" "$lease_ms" "$lease_margin_ms" "$kill_time" "${stop_time:-}" \
  "$dead_past_lease" "$confirm_ms" >"$work/analysis.out" 2>&1 <<'EOF'
import re, sys
watch, victim = sys.argv[1], sys.argv[2]
deadline_ms, lease_ms, margin_ms = map(float, sys.argv[3:6])
confirm_ms = float(sys.argv[9])
signals = [("SIGKILL", float(sys.argv[6]))]
if sys.argv[7]:
    signals.append(("SIGSTOP", float(sys.argv[7])))
services = ["plant", "guidance", "controller", "allocator", "actuator_bank"]
# Who reads the victim's topics in realtime (the bus table, fcs/node/bus_table.hpp).
# The plant reads surface_state only (r, v, u come with it as lineage): it learns of a lost guidance,
# controller or allocator from the service_status lease, like every non-reader.
readers = {"plant": ["guidance", "controller", "actuator_bank"], "guidance": ["controller"],
           "controller": ["allocator"], "allocator": ["actuator_bank"],
           "actuator_bank": ["plant", "allocator"]}[victim]
line = re.compile(r"^event (\w+) source=(\w+) step=-?\d+ condition=(\S*) recv_ns=\d+ recv_wall_ns=(\d+) text=(.*)$")
events = []  # (wall s, id, source, condition, text), in reception order
for l in open(watch, errors="replace"):
    m = line.match(l.rstrip("\n"))
    if m:
        events.append((int(m.group(4)) / 1e9, m.group(1), m.group(2), m.group(3), m.group(5)))
events.sort()
failures = []
# The loop (its first reader) names the victim within three deadline periods; every reader within
# that plus the scheduling delay of a loaded 2-core machine (up to 142 ms seen at a load of 9).
# A non-reader names it once the lease lapsed and stayed lapsed for silence_confirm_ms.
bound_gap_ms = 3 * deadline_ms
scheduling_margin_ms = 200
for signal, t0 in signals:
    first_reader_ms = None
    for peer in services:
        if peer == victim:
            continue
        def lost(e):
            return e[1] == "input_lost" and e[2] == peer and (" from %s missing" % victim) in e[4]
        def back(e):
            return e[1] == "input_returned" and e[2] == peer and (" from %s back" % victim) in e[4]
        def silent(e):
            return e[1] == "peer_lost" and e[2] == peer and e[3] == victim
        first = None
        missing_before = None  # a gap that began before the signal and had not ended: already noticed
        for e in events:
            if e[0] < t0 - 0.001:
                if lost(e):
                    missing_before = (t0,) + e[1:]
                elif back(e):
                    missing_before = None
                continue
            if missing_before is not None:
                first = missing_before
                break
            if lost(e) or silent(e):
                first = e
                break
        if first is None and missing_before is not None:
            first = missing_before
        if first is None:
            # A 1 s hang is shorter than the lease: only the readers of the victim's topics see it.
            if peer in readers or (signal == "SIGKILL" and sys.argv[8] == "1"):
                failures.append("%s: %s never named %s on fcs/event" % (signal, peer, victim))
            continue
        ms = max(0.0, (first[0] - t0) * 1e3)
        how = "gap" if first[1] == "input_lost" else "liveliness"
        print("%s %s: %s detected by %s after %.0f ms (%s)" % (signal, victim, victim, peer, ms, how))
        if peer in readers:
            first_reader_ms = ms if first_reader_ms is None else min(first_reader_ms, ms)
        bound = bound_gap_ms + scheduling_margin_ms if peer in readers else lease_ms + confirm_ms + margin_ms
        if ms > bound:
            failures.append("%s: %s named %s after %.0f ms, expected <= %.0f ms (%s)" %
                            (signal, peer, victim, ms, bound,
                             "3 deadline periods + scheduling margin" if peer in readers
                             else "lease + silence_confirm_ms + margin"))
    if first_reader_ms is not None:
        print("%s %s: first detection after %.0f ms (3 deadline periods: %.0f ms)" %
              (signal, victim, first_reader_ms, bound_gap_ms))
        if first_reader_ms > bound_gap_ms:
            failures.append("%s: first detection of %s after %.0f ms, expected <= %.0f ms (3 deadline periods)" %
                            (signal, victim, first_reader_ms, bound_gap_ms))
for f in failures:
    print("FAILURE " + f)
sys.exit(1 if failures else 0)
EOF
analysis_rc=$?
cat "$work/analysis.out"
[[ $analysis_rc -eq 0 ]] || fail "$(grep FAILURE "$work/analysis.out" | head -n 3 | tr '\n' ';')"
[[ $victim == plant ]] && { note "plant loss: detected, named, every service failed cleanly"; exit 0; }

if [[ $dead_past_lease -eq 1 ]]; then
  grep -q "^event peer_lost source=plant .* condition=$victim " "$watch" || fail "the plant did not report $victim lost"
  grep -q "^event peer_returned source=plant .* condition=$victim " "$watch" ||
    fail "the plant did not report $victim back"
fi
# The restarted instance's last status: FINISHED with steps of its own.
final=$(grep "^service_status $victim " "$watch" | tail -n 1)
[[ $final =~ ^service_status\ $victim\ FINISHED\ .*\ steps=([0-9]+)\  && ${BASH_REMATCH[1]} -gt 0 ]] ||
  fail "the restarted $victim did not finish with outputs of its own: $final"
rejoin=$(watch_after "$restart_time" | sed -n "s/^service_status $victim RUNNING .* recv_wall_ns=\([0-9]*\) .*/\1/p" |
  head -n 1 | awk -v r="$restart_time" '{ printf "%.2f", $1 / 1e9 - r }')
note "restarted $victim joined the loop ${rejoin} s after its start"

# The fail-safe as fcs/event and fcs/surface_health report it, from wall time T on.
failsafe_sequence_after() {
  watch_after "$1" | awk '
    /^event failsafe_entered source=actuator_bank/ { h = 1 }
    h && /^surface_health .* failsafe=1 .*detail=fail-safe: slewing/ { s = 1 }
    s && /^surface_health .* failsafe=1 .*detail=fail-safe: at the fail-safe position/ { r = 1 }
    r && /^event failsafe_exited source=actuator_bank/ { e = 1 } END { exit !e }'
}
case $victim in
  allocator | controller)
    # Commands stop: hold, slew, fail-safe reached; commands back: followed again (SPEC §9).
    for window in "$kill_time" "$stop_time"; do
      failsafe_sequence_after "$window" ||
        fail "actuator_bank did not hold, slew, reach fail-safe and resume after $victim stopped at $window"
    done
    note "actuator_bank failed safe and resumed, after the kill and after the freeze"
    ;;
  guidance)
    # The controller flies on with the last reference: its commands never stop, so no fail-safe
    # episode reaches the fail-safe positions.
    grep -q "^event input_lost source=controller .* condition=fcs/reference .*from guidance missing" "$watch" ||
      fail "controller did not notice"
    ! watch_after "$kill_time" | grep "^surface_health .*detail=fail-safe: at the fail-safe position" >/dev/null ||
      fail "the bank failed safe although the controller flew on"
    ;;
  actuator_bank)
    # The allocator holds its command without surface_state (a node test times it): it saw the gap.
    grep -q "^event input_lost source=allocator .* condition=fcs/surface_state " "$watch" ||
      fail "the allocator did not notice fcs/surface_state missing"
    # No jump: the restarted bank's chains start where the surfaces were frozen (the plant integrates
    # with the latest surface state while there is none): in the plant's trace, its first output is
    # within 10 rate-limit steps of the frozen state. From there on its own rate limits hold.
    /usr/bin/python3 - "$out/trace.csv" "$restart_time" "$run_start" "$FCS_SOURCE_DIR/config/aircraft/ice101.yaml" \
      >"$work/jump.out" 2>&1 <<'EOF'
import csv, math, re, sys
trace, t_restart, t_run = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
rates = [float(x) for x in re.findall(r"rate_limit_deg_s:\s*([0-9.]+)", open(sys.argv[4]).read())]
rows = list(csv.DictReader(open(trace)))
g = [k for k in rows[0] if k.startswith("gamma_")]
steps_allowed = 10
dt = float(rows[1]["t_s"]) - float(rows[0]["t_s"])
bound = [math.radians(r) * dt * steps_allowed for r in rates]
restart_row = min(len(rows) - 1, int((t_restart - t_run) / dt))
frozen = [float(rows[restart_row][c]) for c in g]
if not any(abs(b) > x for b, x in zip(frozen, bound)):
    print("FAILURE surfaces near their initial state at the kill: a jump would not show"); sys.exit(1)
# The restarted bank's first output: the first row after the restart whose surfaces moved.
first = next((i for i in range(restart_row, len(rows)) if [float(rows[i][c]) for c in g] != frozen), None)
if first is None:
    print("FAILURE the surfaces never moved after the restart"); sys.exit(1)
joined = [float(rows[first][c]) for c in g]
print("frozen at %s deg; the restarted bank's first output (t %s s) at %s deg; bound %s deg" % (
    [round(math.degrees(x), 3) for x in frozen], rows[first]["t_s"], [round(math.degrees(x), 3) for x in joined],
    [round(math.degrees(x), 2) for x in bound]))
sys.exit(0 if all(abs(a - b) <= x + 1e-4 for a, b, x in zip(joined, frozen, bound)) else 1)
EOF
    jump_rc=$?
    cat "$work/jump.out"
    [[ $jump_rc -eq 0 ]] || fail "the restarted actuator_bank moved the surfaces by more than the rate limits allow"
    ;;
esac
note "$victim killed, restarted, frozen and resumed: detected, survived, rejoined; the loop completed"

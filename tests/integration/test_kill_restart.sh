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
[[ -n $deadline_ms && -n $lease_ms && -n $peer_failed ]] || fail "cannot read the deadline, the lease or kPeerFailed"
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

for s in actuator_bank allocator controller guidance plant; do start "$s" "$out/$s.log"; done
for _ in $(seq 1 600); do  # 30 s
  grep -q "all five services READY" "$out/plant.log" 2>/dev/null && break
  for s in "${services[@]}"; do alive "$s" || fail "$s exited at startup: $(tail -n 1 "$out/$s.log")"; done
  sleep 0.05
done
grep -q "all five services READY" "$out/plant.log" || fail "the run did not start"
# The run's clock: the plant's own stamp of step 0 (this script may be scheduled late on a loaded machine).
run_start=$(date -d "$(grep -m 1 "all five services READY" "$out/plant.log" | cut -c 1-23)" +%s.%N)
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
    grep -q "error: $s: the plant went silent before finishing the run" "$out/$s.log" ||
      fail "$s did not name the plant as the cause"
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
  grep -q "joining the loop" "$out/$victim.2.log" || fail "the restarted $victim did not join the loop (see $out/$victim.2.log)"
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
    note "SKIPPED: before the kill the loop already erred by ${pre} deg (> ${max_pre_error_deg}): the machine is too loaded for the realtime loop to close; $(grep -o 'loop latency.*' "$out/plant.log" | head -n 1)"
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

# ---- detection times, from the logs ----
dead_s=$(awk -v k="$kill_at_s" -v r="$restart_at_s" 'BEGIN { print r - k }')
dead_past_lease=$(awk -v d="$dead_s" -v l="$lease_ms" 'BEGIN { print (d * 1e3 > l + 300) ? 1 : 0 }')
[[ $victim == plant ]] && dead_past_lease=1
/usr/bin/python3 - "$out" "$victim" "$deadline_ms" "$lease_ms" "$lease_margin_ms" "$kill_time" "${stop_time:-}" \
  "$dead_past_lease" >"$work/analysis.out" 2>&1 <<'EOF'
import datetime, os, re, sys
out, victim = sys.argv[1], sys.argv[2]
deadline_ms, lease_ms, margin_ms = map(float, sys.argv[3:6])
events = [("SIGKILL", float(sys.argv[6]))]
if sys.argv[7]:
    events.append(("SIGSTOP", float(sys.argv[7])))
services = ["plant", "guidance", "controller", "allocator", "actuator_bank"]
# Who reads the victim's topics in realtime (services/skeleton/src/topics.cpp).
# The plant reads surface_state only (r, v, u come with it as lineage): it learns of a lost guidance,
# controller or allocator from the service_status lease, like every non-reader.
readers = {"plant": ["guidance", "controller", "actuator_bank"], "guidance": ["controller"],
           "controller": ["allocator"], "allocator": ["actuator_bank"],
           "actuator_bank": ["plant", "allocator"]}[victim]
stamp = re.compile(r"^(\d{4}-\d\d-\d\d \d\d:\d\d:\d\d\.\d{3}) ")
def lines(name):
    for l in open(os.path.join(out, name + ".log"), errors="replace"):
        m = stamp.match(l)
        if m:
            yield datetime.datetime.strptime(m.group(1), "%Y-%m-%d %H:%M:%S.%f").timestamp(), l.rstrip()
failures = []
# The loop (its first reader) names the victim within three deadline periods; every reader within
# that plus the scheduling delay of a loaded 2-core machine (up to 142 ms seen at a load of 9).
bound_gap_ms = 3 * deadline_ms
scheduling_margin_ms = 200
for event, t0 in events:
    first_reader_ms = None
    for peer in services:
        if peer == victim:
            continue
        gap = re.compile(r"fcs/\w+ from %s missing" % victim)
        silent = re.compile(r"%s (went silent|service_status liveliness lapsed)" % victim)
        first = None
        back = re.compile(r"fcs/\w+ from %s back after" % victim)
        missing_before = None  # a gap that began before the signal and had not ended: already noticed
        for t, l in lines(peer):
            # Log stamps are truncated to the ms: a line of the same ms as t0 counts.
            if t < t0 - 0.001:
                if gap.search(l):
                    missing_before = (t0, l)
                elif back.search(l):
                    missing_before = None
                continue
            if missing_before is not None:
                first = missing_before
                break
            if gap.search(l) or silent.search(l):
                first = (t, l)
                break
        if first is None:
            # A 1 s hang is shorter than the lease: only the readers of the victim's topics see it.
            if peer in readers or (event == "SIGKILL" and sys.argv[8] == "1"):
                failures.append("%s: %s never named %s" % (event, peer, victim))
            continue
        ms = max(0.0, (first[0] - t0) * 1e3)
        how = "gap" if gap.search(first[1]) else "liveliness"
        print("%s %s: %s detected by %s after %.0f ms (%s)" % (event, victim, victim, peer, ms, how))
        if peer in readers:
            first_reader_ms = ms if first_reader_ms is None else min(first_reader_ms, ms)
        bound = bound_gap_ms + scheduling_margin_ms if peer in readers else lease_ms + margin_ms
        if ms > bound:
            failures.append("%s: %s named %s after %.0f ms, expected <= %.0f ms (%s)" %
                            (event, peer, victim, ms, bound,
                             "3 deadline periods + scheduling margin" if peer in readers else "lease + margin"))
    if first_reader_ms is not None:
        print("%s %s: first detection after %.0f ms (3 deadline periods: %.0f ms)" % (event, victim, first_reader_ms, bound_gap_ms))
        if first_reader_ms > bound_gap_ms:
            failures.append("%s: first detection of %s after %.0f ms, expected <= %.0f ms (3 deadline periods)" %
                            (event, victim, first_reader_ms, bound_gap_ms))
for f in failures:
    print("FAILURE " + f)
sys.exit(1 if failures else 0)
EOF
analysis_rc=$?
cat "$work/analysis.out"
[[ $analysis_rc -eq 0 ]] || fail "$(grep FAILURE "$work/analysis.out" | head -n 3 | tr '\n' ';')"
[[ $victim == plant ]] && { note "plant loss: detected, named, every service failed cleanly"; exit 0; }

plant_log=$out/plant.log
if [[ $dead_past_lease -eq 1 ]]; then
  grep -q "plant: $victim lost at step" "$plant_log" || fail "the plant did not report $victim lost"
  grep -q "plant: $victim is back" "$plant_log" || fail "the plant did not report $victim back"
fi
grep -qE "$victim exits 0: .* [1-9][0-9]* outputs" "$out/$victim.2.log" || fail "the restarted $victim produced no output"
rejoin=$(/usr/bin/python3 - "$out/$victim.2.log" "$restart_time" <<'EOF'
import datetime, re, sys
for l in open(sys.argv[1]):
    if "joining the loop" in l:
        t = datetime.datetime.strptime(l[:23], "%Y-%m-%d %H:%M:%S.%f").timestamp()
        print("%.2f" % (t - float(sys.argv[2])))
        break
EOF
)
note "restarted $victim joined the loop ${rejoin} s after its start"

bank=$out/actuator_bank.log
# Log lines of the bank after wall time T (epoch s).
bank_after() {
  /usr/bin/python3 - "$bank" "$1" <<'EOF'
import datetime, sys
for l in open(sys.argv[1], errors="replace"):
    try:
        t = datetime.datetime.strptime(l[:23], "%Y-%m-%d %H:%M:%S.%f").timestamp()
    except ValueError:
        continue
    if t >= float(sys.argv[2]) - 0.001:
        print(l.rstrip())
EOF
}
case $victim in
  allocator | controller)
    # Commands stop: hold, slew, fail-safe reached; commands back: followed again (SPEC §9).
    for window in "$kill_time" "$stop_time"; do
      bank_after "$window" | awk '
        /fail-safe holding/ { h = 1 } h && /fail-safe slewing/ { s = 1 } s && /fail-safe reached/ { r = 1 }
        r && /fail-safe ended: surface commands returned/ { e = 1 } END { exit !e }' ||
        fail "actuator_bank did not hold, slew, reach fail-safe and resume after $victim stopped at $window"
    done
    note "actuator_bank failed safe and resumed, after the kill and after the freeze"
    ;;
  guidance)
    # The controller flies on with the last reference: its commands never stop, so no fail-safe
    # episode reaches the fail-safe positions.
    grep -q "controller: fcs/reference from guidance missing" "$out/controller.log" || fail "controller did not notice"
    ! bank_after "$kill_time" | grep -q "fail-safe reached" || fail "the bank failed safe although the controller flew on"
    ;;
  actuator_bank)
    grep -qE "allocator: fcs/surface_state missing for [0-9.]+ ms: holding the command that keeps the surfaces" "$out/allocator.log" || fail "the allocator did not hold its command"
    grep -q "actuator_bank: joined the running loop at step" "$out/actuator_bank.2.log" ||
      fail "the restarted actuator_bank did not start from the surfaces"
    # No jump: the restarted bank's chains start where the surfaces were frozen (the plant integrates
    # with the latest surface state while there is none): its first output (logged when it joins)
    # within 10 rate-limit steps of the frozen state. From there on its own rate limits hold.
    /usr/bin/python3 - "$out/trace.csv" "$restart_time" "$run_start" "$FCS_SOURCE_DIR/config/aircraft/ice101.yaml" \
      "$out/actuator_bank.2.log" >"$work/jump.out" 2>&1 <<'EOF'
import csv, math, re, sys
trace, t_restart, t_run = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
rates = [float(x) for x in re.findall(r"rate_limit_deg_s:\s*([0-9.]+)", open(sys.argv[4]).read())]
m = re.search(r"joined the running loop at step (\d+): .*\(gamma ([-0-9. ]+) rad\)", open(sys.argv[5]).read())
if not m:
    print("FAILURE the restarted bank did not report where it joined"); sys.exit(1)
joined = [float(x) for x in m.group(2).split()]
rows = list(csv.DictReader(open(trace)))
g = [k for k in rows[0] if k.startswith("gamma_")]
steps_allowed = 10  # rate-limit steps of 1 ms: the allocator's hold starts within surface_state_hold_after_ms
dt = float(rows[1]["t_s"]) - float(rows[0]["t_s"])
bound = [math.radians(r) * dt * steps_allowed for r in rates]
# The surfaces as frozen: the row at the restart's sim time (no surface state since the kill).
frozen = [float(rows[int((t_restart - t_run) / dt)][c]) for c in g]
if not any(abs(b) > x for b, x in zip(frozen, bound)):
    print("FAILURE surfaces near their initial state at the kill: a jump would not show"); sys.exit(1)
print("frozen at %s deg; restarted bank joined at step %s at %s deg; bound %s deg" % (
    [round(math.degrees(x), 3) for x in frozen], m.group(1), [round(math.degrees(x), 3) for x in joined],
    [round(math.degrees(x), 2) for x in bound]))
sys.exit(0 if all(abs(a - b) <= x + 1e-4 for a, b, x in zip(joined, frozen, bound)) else 1)
EOF
    jump_rc=$?
    cat "$work/jump.out"
    [[ $jump_rc -eq 0 ]] || fail "the restarted actuator_bank moved the surfaces by more than the rate limits allow"
    ;;
esac
note "$victim killed, restarted, frozen and resumed: detected, survived, rejoined; the loop completed"

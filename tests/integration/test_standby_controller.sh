#!/usr/bin/env bash
# Hot standby (docs/RESILIENCE.md): realtime run with deploy/launch.sh --standby-controller,
# SIGKILL of the primary controller mid-run (t ~ KILL_AT_S, in the alpha and p transients). Asserts:
# - the readers of fcs/virtual_command (a probe with the allocator's QoS) took the primary's commands,
#   then only the standby's; the allocator's surface commands went on;
# - the largest gap between consecutive commands around the kill is within one deadline plus a
#   stated tolerance (see below); the same for the allocator's output;
# - the standby ran in shadow: both instances' logged weight norms and commands agree while both ran,
#   and the weights the allocator took do not jump at the takeover;
# - the tracking error over the second after the kill stays within the bounds below;
# - the run completes (launch.sh exits 0: one controller lost, the other carried it).
# FCS_STANDBY_FIGURE=FILE.png also plots the run (docs/figures/standby-takeover.png is made so).
# usage: test_standby_controller.sh DOMAIN
source "$(dirname "$0")/lib.sh"
domain=$1
clean_shm_leftovers
readonly kill_at_s=7.5   # sim time of the kill: 1.5 s into the p step, 0.5 s into the alpha step

# 12 s: the kill at 7.5 s, the primary's status lease (2 s) lapses well before the end.
scenario=$(short_scenario paper-deadzone 12)
services_config=$FCS_SOURCE_DIR/config/services.yaml
step_s=$(sed -n 's/^step_s: *\([0-9.e-]*\).*/\1/p' "$scenario")
# The deadline the allocator requests on fcs/virtual_command in realtime (QoS XML).
# (A regular expression: the file's comments hold "--", which strict XML parsers refuse.)
deadline_ms=$(/usr/bin/python3 - "$FCS_SOURCE_DIR/config/qos/fcs_profiles.xml" <<'EOF'
import re, sys
text = open(sys.argv[1]).read()
m = re.search(r'<data_reader profile_name="fcs_command_reader_realtime">.*?<deadline>\s*<period>\s*'
              r'<sec>(\d+)</sec>\s*<nanosec>(\d+)</nanosec>', text, re.S)
if m:
    print(int(m.group(1)) * 1e3 + int(m.group(2)) / 1e6)
EOF
)
[[ -n $deadline_ms ]] || fail "no deadline in fcs_command_reader_realtime"
note "fcs/virtual_command deadline ${deadline_ms} ms, step ${step_s} s"

# Lockstep refuses the standby, with the reason (exit 2).
"$launch" --scenario "$scenario" --domain "$domain" --standby-controller --out "$work/ls" 2>"$work/ls.err"
rc=$?
[[ $rc -eq 2 ]] || { cat "$work/ls.err" >&2; fail "lockstep --standby-controller: exit $rc, expected 2"; }
grep -q -- "--standby-controller: a hot-standby controller runs only with --mode realtime" "$work/ls.err" ||
  { cat "$work/ls.err" >&2; fail "lockstep --standby-controller: no reason given"; }

run_sim "$scenario" "$work/sim"
start=$SECONDS
"$FCS_BIN_DIR/fcs-test-command-probe" --domain "$domain" --services-config "$services_config" --duration-s 80 \
  --out "$work/probe.csv" >"$work/probe.out" 2>&1 &
probe_pid=$!
background_pids+=("$probe_pid")
"$launch" --scenario "$scenario" --mode realtime --standby-controller --domain "$domain" --out "$work/rt" \
  2>"$work/launch.err" &
launch_pid=$!
background_pids+=("$launch_pid")

for _ in $(seq 1 300); do
  grep -q "all five services READY" "$work/rt/plant.log" 2>/dev/null && break
  kill -0 "$launch_pid" 2>/dev/null || break
  sleep 0.1
done
grep -q "all five services READY (and the hot standby controller_standby)" "$work/rt/plant.log" ||
  { cat "$work/launch.err" >&2; fail "the run did not start with the standby"; }
sleep "$kill_at_s"
primary_pid=$(cat "$work/rt/controller.pid")
kill -KILL "$primary_pid"
note "SIGKILL to the primary controller (pid $primary_pid)"
wait "$launch_pid"
launch_rc=$?
wall=$((SECONDS - start))
kill -INT "$probe_pid" 2>/dev/null
wait "$probe_pid"
probe_rc=$?
[[ $probe_rc -eq 0 && -s $work/probe.csv ]] || { cat "$work/probe.out" >&2; fail "the command probe failed ($probe_rc)"; }
cat "$work/launch.err" >&2
[[ $launch_rc -eq 0 ]] || fail "launch.sh exited $launch_rc (one controller lost with a standby: expected 0)"
grep -q "controller exited 137; controller_standby carries on (hot standby)" "$work/launch.err" ||
  fail "launch.sh did not report the takeover"
grep -q "the primary controller went silent; the readers take this standby's commands" "$work/rt/controller_standby.log" ||
  fail "the standby did not notice the primary's loss"

figure=()
[[ -n ${FCS_STANDBY_FIGURE:-} ]] && figure=(--plot "$FCS_STANDBY_FIGURE")
/usr/bin/python3 "$FCS_SOURCE_DIR/tests/integration/standby_takeover.py" --probe "$work/probe.csv" \
  --trace "$work/rt/trace.csv" --sim-trace "$work/sim/trace.csv" --primary-log "$work/rt/controller.log" \
  --standby-log "$work/rt/controller_standby.log" --deadline-ms "$deadline_ms" --step-s "$step_s" "${figure[@]}" \
  >"$work/numbers.txt" || fail "standby_takeover.py failed"
cat "$work/numbers.txt"
num() { awk -v k="$1" '$1 == k { print $2 }' "$work/numbers.txt"; }

# The readers' owner moved from the primary to the standby, once, and never back.
[[ $(num takeover) -eq 1 ]] || fail "no standby command after the primary's last one"
assert_ge "commands from the primary" "$(num from_primary)" 1000
assert_ge "commands from the standby after the kill" "$(num from_standby)" 1000
[[ $(num primary_after_takeover) -eq 0 ]] || fail "commands from the primary after the takeover"

# Takeover timing. The reader drops the owner when its deadline passes without a sample and takes
# the standby's next one: the gap is the deadline plus up to one loop period until the standby's
# next command, plus delivery and scheduling. Tolerance: 2 loop periods, plus the scheduling jitter
# this run's loop already showed -- the longest gap between the primary's own commands in the
# second before the kill, less one period (at least 8 ms: one delay at the kill after quiet gaps
# measured 12.7 ms; the limit stays below the 20 ms liveliness lease, the next slower path). On this
# 2-core machine shared by four builds (load average 5-10) the loop alone leaves gaps of up to ~20 ms; measured takeovers: 4.5,
# 5.3, 6.4 ms on a quieter machine, 15.4 ms at a load of 8.8 with 19 ms gaps before the kill. A
# takeover by any slower path (the status lease, 2 s; the participant lease, 10 s) fails this.
jitter_ms=$(awk -v g="$(num max_gap_before_kill_ms)" -v p="$step_s" 'BEGIN { j = g - 1e3 * p; print (j > 8 ? j : 8) }')
limit_ms=$(awk -v d="$deadline_ms" -v p="$step_s" -v j="$jitter_ms" 'BEGIN { print d + 2e3 * p + j }')
assert_le "takeover gap on fcs/virtual_command (ms)" "$(num takeover_gap_ms)" "$limit_ms"
# The allocator answered the standby's commands at once: its output has no longer gap across the takeover.
assert_le "takeover gap on fcs/surface_command (ms)" "$(num takeover_gap_surface_command_ms)" "$limit_ms"
note "takeover: $(num takeover_gap_ms) ms between the primary's last and the standby's first command" \
  "(limit ${limit_ms} ms: deadline ${deadline_ms} ms + 2 periods + jitter ${jitter_ms} ms); allocator output gap" \
  "$(num takeover_gap_surface_command_ms) ms; largest command gaps: $(num max_gap_before_kill_ms) ms in the second" \
  "before the kill, $(num max_gap_after_takeover_ms) ms in the second after"

# The shadow: while both ran, the standby's weights were the primary's. Bit for bit on a quiet
# machine; under load an instance may skip a superseded state (one Euler step of 2 dt) or pair a
# state with the reference one step older, which moves ||W_hat|| by up to 1.8% (measured, at step
# 500 where it is 0.026). 5% still fails a standby that missed the first second of adaptation
# (||W_hat|| 0.05 of 0.35 at the kill) or did not adapt.
assert_ge "weight-norm steps compared" "$(num weight_steps_compared)" 10
assert_le "weight-norm relative difference, primary vs standby" "$(num weight_norm_max_rel_diff)" 0.05
assert_le "weight-norm jump at the takeover (relative)" "$(num weight_norm_jump_rel)" 0.05

# Tracking over the second after the kill (sim time from the primary's last command), the alpha and
# p transients under way, against the same loop's second before the kill. Measured (max abs error,
# after / before): alpha 4.5 / 5.7, 5.8 / 6.3, 12.4 / 8.1 deg; p 16.5 / 14.7, 21.6 / 18.2,
# 15.2 / 23.9 deg/s, at load averages of 5-10 (fcs-sim, the ideal loop, over the second after: 2.8
# deg, 0.4 deg/s; realtime on this shared 2-core machine loses the rest to loop delay, as
# test_realtime_tracks.sh shows; at a load of 9.6, beta reached 9.6 deg after the kill). Bound: at
# most twice the second before plus a margin for the load (5 deg, 20 deg/s), and never beyond 20 deg (a third of test_supervision.sh's bound for a loop that lost its
# controller for a while, 60 deg): the takeover must not turn a tracking loop into a worse one.
bound() { awk -v b="$1" -v m="$2" -v cap="$3" 'BEGIN { x = 2 * b + m; print (x < cap ? x : cap) }'; }
assert_le "max |alpha - alpha_ref| after the kill (deg)" "$(num after_kill_max_alpha_err_deg)" \
  "$(bound "$(num before_kill_max_alpha_err_deg)" 5 20)"
assert_le "max |beta - beta_ref| after the kill (deg)" "$(num after_kill_max_beta_err_deg)" \
  "$(bound "$(num before_kill_max_beta_err_deg)" 5 20)"
assert_le "max |p - p_ref| after the kill (deg/s)" "$(num after_kill_max_p_err_deg_s)" \
  "$(bound "$(num before_kill_max_p_err_deg_s)" 20 100)"
m=$work/rt/metrics.json
[[ $(json_number "$m" bounded) == True ]] || fail "the state left the finite range"
note "tracking over the second after the kill at t = $(num t_kill_s) s (max abs error; the second before in brackets):" \
  "alpha $(num after_kill_max_alpha_err_deg) ($(num before_kill_max_alpha_err_deg)) deg," \
  "beta $(num after_kill_max_beta_err_deg) ($(num before_kill_max_beta_err_deg)) deg," \
  "p $(num after_kill_max_p_err_deg_s) ($(num before_kill_max_p_err_deg_s)) deg/s"
note "wall time ${wall} s"

#!/usr/bin/env bash
# Realtime: the plant ticks at the scenario's rate (1 / step_s: 1 kHz for the paper's, 2 kHz for
# deadzone-2khz) on the wall clock and the paper scenario still tracks. The
# bounds hold on a loaded 2-core machine (measured at a load average of 11: rms alpha 1.6 deg,
# rms p 4.7 deg/s, loop latency p50 2.4 ms; at a load of 9 with a lockstep run beside it: rms
# alpha 2.85, beta 2.73 deg, p 15.6 deg/s, p50 12.6 ms, before realtime readers took only the
# newest sample), loose against the lockstep numbers (rms alpha 1.31 deg, rms p 1.43 deg/s; realtime
# at a load of 6: rms alpha 1.31, p 1.45), yet a loop that does not close fails them: the open loop is
# unstable (lateral eigenvalue +0.435 /s, a factor e^(0.435 * 20) ~ 6000 over the run).
# usage: test_realtime_tracks.sh SCENARIO DOMAIN [DURATION_S]: config/scenarios/SCENARIO.yaml, in
# full or shortened to DURATION_S (at least 10 s: the reference steps come at 6 and 7 s).
source "$(dirname "$0")/lib.sh"
name=$1 domain=$2 duration_s=${3:-}
clean_shm_leftovers

if [[ -n $duration_s ]]; then
  scenario=$(short_scenario "$name" "$duration_s")
else
  scenario=$FCS_SOURCE_DIR/config/scenarios/$name.yaml
fi
duration_s=$(sed -n 's/^duration_s: *//p' "$scenario")
step_s=$(sed -n 's/^step_s: *//p' "$scenario")
steps=$(awk -v d="$duration_s" -v h="$step_s" 'BEGIN { printf "%d", d / h + 0.5 }')
start=$SECONDS
"$launch" --scenario "$scenario" --mode realtime --domain "$domain" --out "$work/rt" 2>"$work/launch.err" ||
  { cat "$work/launch.err" >&2; fail "launch.sh exited non-zero"; }
wall=$((SECONDS - start))
m=$work/rt/metrics.json
cat "$m"
[[ $(json_number "$m" steps) -eq $steps ]] || fail "expected $steps steps ($duration_s s of $step_s s)"
[[ $(json_number "$m" bounded) == True ]] || fail "the state left the finite range"
# A run of D seconds ticks for D seconds: neither faster (it would not be real time) nor much slower.
assert_ge "wall time (s)" "$wall" "${duration_s%.*}"
assert_le "wall time (s)" "$wall" $((2 * ${duration_s%.*}))
# Tracking: the reference steps are 5 deg and 10 deg/s; the loop closes with a few ms of delay.
assert_le rms_alpha_deg "$(json_number "$m" rms alpha_deg)" 4.0
assert_le rms_beta_deg "$(json_number "$m" rms beta_deg)" 4.0
assert_le rms_p_deg_s "$(json_number "$m" rms p_deg_s)" 20.0
assert_le max_abs_alpha_deg "$(json_number "$m" max_abs alpha_deg)" 12.0
# Loop latency is measured, per step: most steps must come back, and within a few periods.
assert_ge loop_latency_samples "$(json_number "$m" loop_latency_samples)" $((steps / 2))
p50=$(json_number "$m" loop_latency_us p50)
p99=$(json_number "$m" loop_latency_us p99)
max=$(json_number "$m" loop_latency_us max)
assert_le loop_latency_p50_us "$p50" 20000
assert_ge loop_latency_max_us "$max" "$p99"
assert_ge loop_latency_p99_us "$p99" "$p50"
# The trace's r, v and u come from surface_state's lineage (the plant reads nothing else): alpha_ref
# must be the reference profile (5 deg on [7, 13) s), v and u must move.
/usr/bin/python3 - "$work/rt/trace.csv" <<'EOF_PY' || fail "trace.csv lacks the lineage's r, v, u"
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
ref = [float(r["alpha_ref_rad"]) for r in rows if 7.5 <= float(r["t_s"]) < 12.0]
quiet = [float(r["alpha_ref_rad"]) for r in rows if float(r["t_s"]) < 6.5]
ok = ref and all(abs(x - math.radians(5.0)) < 1e-12 for x in ref) and all(x == 0.0 for x in quiet)
ok = ok and max(abs(float(r["v_roll_rad_s2"])) for r in rows) > 0 and max(abs(float(r["u_left_elevon_rad"])) for r in rows) > 0
sys.exit(0 if ok else 1)
EOF_PY
# Realtime services run SCHED_FIFO (config realtime_fifo_priority), or say why they could not.
for s in plant guidance controller allocator actuator_bank; do
  grep -qE "realtime: every thread runs SCHED_FIFO at priority [0-9]+|SCHED_FIFO refused" "$work/rt/$s.log" ||
    fail "$s.log says nothing of its SCHED_FIFO scheduling"
done
# The per-sample dump behind those figures: one row per surface state received, the same p50.
lat=$work/rt/loop_latency.csv
[[ $(head -n 1 "$lat") == "step,latency_us" ]] || fail "loop_latency.csv: no header"
[[ $(($(wc -l <"$lat") - 1)) -eq $(json_number "$m" loop_latency_samples) ]] ||
  fail "loop_latency.csv has $(($(wc -l <"$lat") - 1)) rows, metrics.json counts $(json_number "$m" loop_latency_samples)"
# metrics.json's quantiles come from a fixed-memory histogram: within its stated relative error of
# the exact nearest-rank values; the maximum is exact.
err=$(json_number "$m" loop_statistics_relative_error)
/usr/bin/python3 - "$lat" "$p50" "$p99" "$max" "$err" <<'EOF_PY' || fail "loop_latency.csv does not give metrics.json's p50, p99 and max"
import csv, math, sys
v = sorted(float(r["latency_us"]) for r in csv.DictReader(open(sys.argv[1])))
p50, p99, mx, err = (float(a) for a in sys.argv[2:6])
rank = lambda p: v[min(len(v), max(math.ceil(p / 100 * len(v)), 1)) - 1]  # nearest rank
ok = abs(rank(50) - p50) <= err * rank(50) * (1 + 1e-9) and abs(rank(99) - p99) <= err * rank(99) * (1 + 1e-9)
ok = ok and abs(v[-1] - mx) <= 1e-9 * mx and 0 < err < 0.01
if not ok: print(f"exact p50 {rank(50)} p99 {rank(99)} max {v[-1]}; metrics {p50} {p99} {mx}, error {err}")
sys.exit(0 if ok else 1)
EOF_PY
note "$steps steps at $step_s s: loop latency p50 ${p50} us, p99 ${p99} us, max ${max} us; deadline misses $(json_number "$m" deadline_misses)"

#!/usr/bin/env bash
# The main job: installs dependencies, builds, then flies the paper scenario (SPEC A10) across the
# five DDS service processes in lockstep, under dead zone and under backlash, adaptive NN against
# the baseline, recording the bus to MCAP; writes metrics and the paper's figures.
#
#   out/paper/<scenario>/   trace.csv, metrics.json, <service>.log, run.mcap
#   out/paper/figures/      paper-<nonlinearity>-states.png|svg, -surfaces.png|svg
#
# Environment: FCS_OUT_DIR (default out/paper), FCS_DOMAIN (default 11), FCS_MODE (lockstep|realtime).
set -euo pipefail
cd "$(dirname "$0")/.."
./deploy/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2

out=${FCS_OUT_DIR:-out/paper}
domain=${FCS_DOMAIN:-11}
mode=${FCS_MODE:-lockstep}
mkdir -p "$out/figures"

for nl in deadzone backlash; do
  for variant in "" -baseline; do
    name="paper-$nl$variant"
    rm -rf "${out:?}/$name"
    ./deploy/launch.sh --scenario "config/scenarios/$name.yaml" --mode "$mode" --domain "$domain" \
      --out "$out/$name" --record "$out/$name/run.mcap"
  done
  ./tools/fcs-plot/fcs-plot "$out/paper-$nl" "$out/paper-$nl-baseline" --out "$out/figures" \
    --prefix "paper-$nl" --label "adaptive NN" --label "baseline" \
    --title "paper-$nl over five DDS processes ($mode)"
done

# One line per run, from metrics.json.
/usr/bin/python3 - "$out" <<'PY'
import json, os, sys
out = sys.argv[1]
print("%-26s %10s %10s %12s %14s" % ("run", "RMS a deg", "RMS b deg", "RMS p deg/s", "alloc err rms"))
for name in ["paper-deadzone", "paper-deadzone-baseline", "paper-backlash", "paper-backlash-baseline"]:
    m = json.load(open(os.path.join(out, name, "metrics.json")))
    print("%-26s %10.4f %10.4f %12.4f %14.4f" % (name, m["rms"]["alpha_deg"], m["rms"]["beta_deg"],
                                                 m["rms"]["p_deg_s"], m["allocation_error_rms"]))
PY
echo "run-paper: runs, recordings and logs in $out/<scenario>/, figures in $out/figures/"

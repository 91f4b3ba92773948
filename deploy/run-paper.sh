#!/usr/bin/env bash
# The main job: installs dependencies, builds, runs the paper scenarios and writes metrics and figures.
# Output: out/paper/<scenario>/{trace.csv,metrics.json} and out/paper/figures/*.png|svg
set -euo pipefail
cd "$(dirname "$0")/.."
./deploy/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
out=${FCS_OUT_DIR:-out/paper}
mkdir -p "$out"
for nl in deadzone backlash; do
  for variant in "" -baseline; do
    ./build/bin/fcs-sim --scenario "config/scenarios/paper-$nl$variant.yaml" --out "$out/paper-$nl$variant"
  done
  ./tools/fcs-plot/fcs-plot "$out/paper-$nl" "$out/paper-$nl-baseline" --out "$out/figures" --prefix "paper-$nl" \
    --title "paper-$nl: adaptive NN vs baseline"
done
echo "run-paper: results in $out"

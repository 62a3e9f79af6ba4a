#!/usr/bin/env bash
# Whole creep runs at several specimen widths (height = width) and seeds, each
# from its own deposition, two at a time (JOBS=N to change): the seed
# scatter and whole-run cost by size. A finished run is not run again. Then
#   python3 bench/seed_scatter.py OUT.csv 300mm=DIR/w0.3 400mm=DIR/w0.4
#   bash bench/seed_scatter.sh DIR scenarios/oedometer_400mm.toml "0.3 0.4" "1 2 3"
# SET="key=value ..." adds those settings to every run.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?output directory}
scenario=${2:-scenarios/oedometer_400mm.toml}
widths=${3:-"0.4"}
seeds=${4:-"1 2 3"}
jobs=()
for width in $widths; do
  for seed in $seeds; do
    dir="$out/w$width/s$seed"
    [ -f "$dir/summary.json" ] && continue
    mkdir -p "$out/w$width"
    jobs+=("$width $seed $dir")
  done
done
[ ${#jobs[@]} -eq 0 ] && exit 0
export ROCKCREEP="${ROCKCREEP:-./build/rockcreep}" SCENARIO="$scenario" SET="${SET:-}"
printf '%s\n' "${jobs[@]}" | xargs -P "${JOBS:-2}" -L 1 bash -c \
  'extra=(); for s in $SET; do extra+=(--set "$s"); done
   "$ROCKCREEP" run "$SCENARIO" --out "$2" --force --seed "$1" --set sample.width_m="$0" \
     --set sample.height_m="$0" --set output.vtk=false "${extra[@]}" 2> "$2.log" ||
     echo "failed: $2"'

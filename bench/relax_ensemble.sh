#!/usr/bin/env bash
# Ensemble bias of the relaxation profiles (issue 9): the small oedometer
# specimen at the given stresses, several seeds per setting, two runs at a
# time. Then bench/relax_table.py DIR summarises (means, spreads, z-scores).
# A setting is a numerics.profile value, or NAME:KEY=VALUE,KEY=VALUE (the
# box2d profile with those parameters, overridable).
#   bash bench/relax_ensemble.sh DIR "default reference" "1 2 3 4" "1.14e6 0.74e6"
#   bash bench/relax_ensemble.sh DIR "strain_only:numerics.force_tolerance=1" "1 2 3 4"
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?output directory}
profiles=${2:-"default reference"}
seeds=${3:-"1 2 3 4 5 6 7 8"}
stresses=${4:-"1.14e6"}
mkdir -p "$out"
jobs=()
for stress in $stresses; do
  for setting in $profiles; do
    name=${setting%%:*}
    sets="numerics.profile=$name"
    [ "$name" != "$setting" ] && sets="numerics.profile=box2d,${setting#*:}"
    for seed in $seeds; do
      dir="$out/${name}_s${stress}_seed${seed}"
      [ -f "$dir/summary.json" ] && continue
      jobs+=("$sets $stress $seed $dir")
    done
  done
done
export ROCKCREEP="${ROCKCREEP:-./build/rockcreep}"
printf '%s\n' "${jobs[@]}" | xargs -P "${JOBS:-2}" -L 1 bash -c \
  'sets=(); IFS=, read -ra kv <<< "$0"; for s in "${kv[@]}"; do sets+=(--set "$s"); done
   "${ROCKCREEP:-./build/rockcreep}" run scenarios/oedometer_small.toml --out "$3" --force --seed "$2" \
     --set test.stress_Pa="$1" "${sets[@]}" --set output.vtk=false \
     --set output.tables=false 2> "$3.log" || echo "failed: $3"'

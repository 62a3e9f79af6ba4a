#!/usr/bin/env bash
# Runs the oedometer creep test at the paper's seven stress levels, two at a
# time, and prints a summary table. Extra arguments go to every run, e.g. a
# reduced specimen:  scripts/stress_sweep.sh runs/sweep --set sample.width_m=0.12 --set sample.height_m=0.12
set -euo pipefail
out=${1:-runs/sweep}
shift || true
bin=${ROCKCREEP:-build/rockcreep}
mkdir -p "$out"
levels=(0.54 0.74 1.14 1.34 1.54 1.74 1.94)
run() {
  local s=$1
  "$bin" run scenarios/oedometer_creep.toml --out "$out/$s" --set test.stress_Pa=${s}e6 "${@:2}" > "$out/$s.log" 2>&1
}
for ((i = 0; i < ${#levels[@]}; i += 2)); do
  run "${levels[i]}" "$@" &
  if ((i + 1 < ${#levels[@]})); then run "${levels[i + 1]}" "$@" & fi
  wait
done
printf '| stress MPa | particles | instantaneous strain | creep strain | lambda_t | clusters broken | events | end time s | wall s |\n|---|---|---|---|---|---|---|---|---|\n'
for s in "${levels[@]}"; do
  /usr/bin/python3 - "$out/$s" "$s" <<'PY'
import json, sys
d = json.load(open(sys.argv[1] + "/summary.json"))
m = json.load(open(sys.argv[1] + "/manifest.json"))
f = d["failures"]
lam = d["lambda_t"]
print(f"| {sys.argv[2]} | {d['particles']} | {d['instantaneous_strain']:.5f} | {d['creep_strain']:.5f} | "
      f"{lam if lam is None else f'{lam:.2e}'} | {d['clusters_broken']} | {f['critical'] + f['subcritical']} | "
      f"{d['end_time_s']:.3g} | {m['wall_time_s']:.0f} |")
PY
done

#!/usr/bin/env bash
# One command on a fresh machine: install, build, run the default scenario
# (the oedometric creep test at 1.14 MPa) into runs/default, then its figures
# (runs/default/figures) and its comparison with the paper's published
# results (runs/default/comparison/paper_results). Run again, it keeps a
# complete run and resumes an interrupted or killed one.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
run=runs/default
status=""
if [ -f "$run/manifest.json" ]; then
  status=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1])).get("status",""))' "$run/manifest.json")
fi
case "$status" in
  complete) echo "setup-and-run: $run is complete: kept (remove it to run again)" >&2 ;;
  interrupted|running) ./build/rockcreep resume "$run" ;;
  *) ./build/rockcreep run scenarios/oedometer_creep.toml --out "$run" --force ;;
esac
./build/rockcreep plot "$run"
./build/rockcreep compare "$run" data/paper_results.toml

#!/usr/bin/env bash
# One command on a fresh machine: install, build, run the default scenario
# (the oedometric creep test at 1.14 MPa) into runs/default, then its figures
# (runs/default/figures) and its comparison with the paper's published
# results (runs/default/comparison/paper_results).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/rockcreep run scenarios/oedometer_creep.toml --out runs/default
./build/rockcreep plot runs/default
./build/rockcreep compare runs/default data/paper_results.toml

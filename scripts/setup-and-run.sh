#!/usr/bin/env bash
# One command on a fresh machine: install, build, and run the default scenario
# (the oedometric creep test at 1.14 MPa) into runs/default.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/rockcreep run scenarios/oedometer_creep.toml --out runs/default

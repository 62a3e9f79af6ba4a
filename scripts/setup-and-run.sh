#!/usr/bin/env bash
# One command on a fresh machine: install dependencies, build, and run the
# default scenario into runs/default.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build build -j"$(nproc)"
./build/rockcreep run scenarios/oedometer_creep.toml --out runs/default

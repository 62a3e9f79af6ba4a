#!/usr/bin/env bash
# One command on a fresh machine: install, build, run the test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure

#!/usr/bin/env bash
# README command 2: install, build, and run the default test suite (unit, component and
# integration tests; benchmarks are separate: scripts/bench_*.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --preset release -L 'unit|component|integration' -j 2 --timeout 900 "$@"

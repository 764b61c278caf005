#!/usr/bin/env bash
# README command 1: install, build, and run the default simulated search (forest world,
# lockstep, every component in its own process); the run report lands in runs/<run-id>/.
# Extra arguments go to launch_scripts/run_sim.sh (e.g. --world garage --seed 3).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
exec launch_scripts/run_sim.sh --world forest --mode lockstep "$@"

#!/usr/bin/env bash
# Installs the Debian packages (idempotent) and builds the release preset.
# Usage: scripts/build.sh [cmake --build args...]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" "$@"

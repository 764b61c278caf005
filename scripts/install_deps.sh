#!/usr/bin/env bash
# Installs every Debian 12 package SLIDER-DDS needs to build, test and run.
# Idempotent; run as root (or with sudo) on Debian 12 (bookworm).
set -euo pipefail

PKGS=(
  build-essential cmake ninja-build pkg-config git
  cyclonedds-dev cyclonedds-tools           # DDS transport (C API) + idlc code generator
  libeigen3-dev                             # linear algebra in every core
  libopencv-dev                             # image handling, rendering, plots
  libapriltag-dev                           # tag36h11 rendering (sim) and detection (perception)
  libspdlog-dev libfmt-dev                  # logging facade
  libyaml-cpp-dev                           # config files
  libgtest-dev libgmock-dev                 # unit/component/integration tests
  libbenchmark-dev                          # micro-benchmarks
  nlohmann-json3-dev                        # reports, benchmark output, JSON CLI output
  libcli11-dev                              # command-line parsing
  libnanoflann-dev                          # kd-trees (history poses, point store)
  iproute2 procps                           # network-namespace tests, process stats
  python3                                   # small report/compare helpers
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#PKGS[@]} packages already installed"
  exit 0
fi
echo "install_deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"

#!/usr/bin/env bash
# Installs the Debian packages forearm needs to build, test and run. Idempotent: it asks dpkg
# first and calls apt-get only for what is missing, so a second run is a no-op.
# Usage: scripts/setup.sh            (as root, or with sudo available)
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake pkg-config git python3
  # buses and algorithms
  liblcm-dev liblcm-bin libglib2.0-dev libeigen3-dev libceres-dev
  # rendering and devices
  libglfw3-dev libglm-dev libosmesa6-dev libgl-dev libhidapi-dev libstb-dev libimgui-dev
  # files, options, logging
  libcli11-dev nlohmann-json3-dev libfmt-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # plots of the offline tools (forearm-allan)
  python3-numpy python3-matplotlib
  # network namespaces and process tools used by integration tests
  iproute2 procps util-linux time
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "forearm setup: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    echo "forearm setup: need root to install ${missing[*]}; run 'sudo make setup'" >&2
    exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
# Refresh the package lists only when they are missing or older than a day.
if [ -z "$(find /var/lib/apt/lists -maxdepth 1 -name '*Packages*' -mtime -1 2>/dev/null | head -n 1)" ]; then
  $SUDO apt-get update -q
fi
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"

#!/usr/bin/env bash
# Installs the Debian packages forearm needs to build, test and run. Idempotent: it asks dpkg
# first and calls apt-get only for what is missing, so a second run is a no-op.
# Usage: scripts/setup.sh            (as root, or with sudo available)
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake pkg-config git python3 ccache
  # buses and algorithms
  liblcm-dev liblcm-bin libglib2.0-dev libeigen3-dev libceres-dev
  # rendering and devices
  libglfw3-dev libglm-dev libosmesa6-dev libgl-dev libhidapi-dev libstb-dev libimgui-dev
  # the window's X11 handle (pointer confinement: glfw3native.h includes Xlib and Xrandr)
  libx11-dev libxrandr-dev
  # files, options, logging
  libcli11-dev nlohmann-json3-dev libfmt-dev libexpat1-dev libtomlplusplus-dev
  # the IMU board's firmware (make firmware): compiler, C library and the Arduino core's USB code
  gcc-avr binutils-avr avr-libc arduino-core-avr
  # tests and benchmarks; clang-format for the style check (ctest 'format', make format)
  libgtest-dev libgmock-dev libbenchmark-dev clang-format
  # plots of the offline tools (forearm-allan); python3-venv for the LSL venv below
  python3-numpy python3-matplotlib python3-venv
  # network namespaces and process tools used by integration tests
  iproute2 procps util-linux time
  # the windowed tests: an X server without a screen, X input (XTest), screenshots (xwd)
  xvfb xdotool x11-apps x11-utils
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

install_lsl_venv() {
  # liblsl, the library every LSL app and LabRecorder use, comes in PyPI's pylsl wheel
  # (pylsl/lib/liblsl.so, no headers: src/lsl/lsl_c_api.h declares what forearm calls); pyxdf is
  # the maintained XDF reader the tests check forearm's own XDF reader against. Both live in a
  # project venv (.venv, or FOREARM_VENV) so Debian's numpy/matplotlib stay as they are.
  local venv="${FOREARM_VENV:-$(cd "$(dirname "$0")/.." && pwd)/.venv}"
  if [ -x "$venv/bin/python" ] && "$venv/bin/python" -c 'import pylsl, pyxdf' >/dev/null 2>&1 \
     && ls "$venv"/lib/python3*/site-packages/pylsl/lib/liblsl.so* >/dev/null 2>&1; then
    return 0
  fi
  echo "forearm setup: creating the LSL venv in $venv (pylsl $PYLSL_VERSION, pyxdf $PYXDF_VERSION)"
  /usr/bin/python3 -m venv "$venv"
  "$venv/bin/python" -m pip install -q --disable-pip-version-check \
    "pylsl==$PYLSL_VERSION" "pyxdf==$PYXDF_VERSION"
}
PYLSL_VERSION=1.18.6   # liblsl 1.18
PYXDF_VERSION=1.17.5

if [ ${#missing[@]} -eq 0 ]; then
  install_lsl_venv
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
install_lsl_venv

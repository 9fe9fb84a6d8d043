#!/usr/bin/env bash
# Installs the Debian 12 packages heed needs, and nothing when they are all there (idempotent).
# Runs apt-get as root, or through sudo when started as another user.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git ccache
  lld              # the linker (CMakeLists.txt: a test links in a tenth of ld.bfd's time)
  libopencv-dev opencv-data libeigen3-dev
  libosmesa6-dev libassimp-dev assimp-utils assimp-testmodels libglm-dev
  libusb-1.0-0-dev libdc1394-dev umockdev libumockdev-dev
  nlohmann-json3-dev libyaml-cpp-dev libcli11-dev
  libtinyxml2-dev  # OpenCV stereo calibration files in XML (hardware/)
  clang            # tools/dev.sh fuzz: libFuzzer targets (tests/fuzz)
  libclang-rt-dev  # tools/dev.sh fuzz: the fuzzer and sanitizer runtimes
  libgtest-dev libgmock-dev libbenchmark-dev
  python-matplotlib-data
  xvfb xauth    # tests only: the live view window in a virtual X server
  opencv-doc    # tests only: real chessboard stereo pairs (examples/data/left01.jpg ...)
  libzstd-dev zlib1g-dev libssl-dev  # MCAP files: zstd chunks, CRC-32, base64
  nodejs        # tests only: the MCAP read-back (tests/mcap/reader), the reports in a browser
  chromium      # tests only: the reports loaded headless (tests/tools/report_browser.js)
)
# npm ships inside some nodejs builds; Debian's own package only when it is missing.
command -v npm >/dev/null || packages+=(npm)

# Tests only: @mcap/core reads heed's MCAP files back (versions pinned in package-lock.json).
npm_test_tools() {
  local dir
  dir="$(dirname "$(readlink -f "$0")")/../tests/mcap/reader"
  [ -f "$dir/node_modules/@mcap/core/package.json" ] && return 0
  echo "setup: npm ci in tests/mcap/reader"
  (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error)
}

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages are installed"
  npm_test_tools
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  if ! command -v sudo >/dev/null; then
    echo "setup: missing packages (${missing[*]}) and not root; install sudo or run as root" >&2
    exit 1
  fi
  sudo_cmd=(sudo)
fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
npm_test_tools

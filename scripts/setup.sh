#!/bin/sh
# Installs cairn's build and test dependencies from Debian 12 packages. Idempotent: packages that
# are already installed are left alone. Works as root, or as a user with sudo.
set -eu

PACKAGES="build-essential cmake pkg-config git
libeigen3-dev nlohmann-json3-dev libcli11-dev
libpcl-dev libfcl-dev libompl-dev coinor-libclp-dev libbullet-dev
libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
libgtest-dev libgmock-dev libbenchmark-dev iproute2
libjs-three chromium"
# Eclipse Cyclone DDS (libddsc, idlc, security plugins): the interop peer of tests/interop (issue 22).
PACKAGES="$PACKAGES cyclonedds-dev cyclonedds-tools"
# node and npm for the independent MCAP reader of the tests (skipped where some node is installed).
if ! command -v npm >/dev/null 2>&1; then PACKAGES="$PACKAGES nodejs npm"; fi
# The fuzz targets and the clang sanitizer builds (scripts/fuzz.sh, scripts/tsan.sh).
PACKAGES="$PACKAGES clang libclang-rt-14-dev"

missing=""
for p in $PACKAGES; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing="$missing $p"
  fi
done

# The independent MCAP reader of the tests (tests/mcap_reader: @mcap/core, pinned in its
# package-lock.json), installed with npm into tests/mcap_reader/node_modules (not in git).
setup_mcap_reader() {
  dir="$(cd "$(dirname "$0")/.." && pwd)/tests/mcap_reader"
  if [ -d "$dir/node_modules/@mcap/core" ]; then return 0; fi
  if ! command -v npm >/dev/null 2>&1; then
    echo "setup: npm not found; the MCAP reader test will be skipped (install nodejs and npm)" >&2
    return 0
  fi
  echo "setup: npm ci in $dir"
  (cd "$dir" && npm ci --no-audit --no-fund)
}

if [ -z "$missing" ]; then
  echo "setup: all dependencies are installed"
  setup_mcap_reader
  exit 0
fi

if [ "$(id -u)" -eq 0 ]; then
  SUDO=""
elif command -v sudo >/dev/null 2>&1; then
  SUDO="sudo"
else
  echo "setup: need root or sudo to install:$missing" >&2
  exit 2
fi

echo "setup: installing$missing"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
# shellcheck disable=SC2086
$SUDO apt-get install -y -qq --no-install-recommends $missing
setup_mcap_reader

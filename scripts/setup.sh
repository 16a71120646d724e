#!/bin/sh
# Installs cairn's build and test dependencies from Debian 12 packages. Idempotent: packages that
# are already installed are left alone. Works as root, or as a user with sudo.
set -eu

PACKAGES="build-essential cmake pkg-config git
libeigen3-dev nlohmann-json3-dev libcli11-dev
libpcl-dev libfcl-dev libompl-dev coinor-libclp-dev libbullet-dev
libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
libgtest-dev libgmock-dev libbenchmark-dev iproute2"
# The fuzz targets and the clang sanitizer builds (scripts/fuzz.sh, scripts/tsan.sh).
PACKAGES="$PACKAGES clang libclang-rt-14-dev"

missing=""
for p in $PACKAGES; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing="$missing $p"
  fi
done

if [ -z "$missing" ]; then
  echo "setup: all dependencies are installed"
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

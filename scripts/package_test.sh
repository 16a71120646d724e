#!/bin/sh
# The Debian package test: builds the DEB packages of the build in BUILD_DIR (default build/,
# made by scripts/build.sh) with CPack, installs them on this machine with apt-get (which
# installs their Depends from Debian), runs the packaged `cairn` (--help, `analyze` on
# examples/scene.pcd) and removes the packages again. Needs root or sudo. The .deb files stay in
# BUILD_DIR (cairn_VERSION_ARCH.deb, cairn-dev_VERSION_ARCH.deb).
set -eu
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-"$ROOT/build"}
if [ "$(id -u)" -eq 0 ]; then SUDO=""; else SUDO="sudo"; fi
WORK=$(mktemp -d "${TMPDIR:-/tmp}/cairn-deb.XXXXXX")
remove() {
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get purge -y -qq cairn cairn-dev >/dev/null 2>&1 || true
  rm -rf "$WORK"
}
trap remove EXIT

(cd "$BUILD_DIR" && rm -f cairn_*.deb cairn-dev_*.deb && cpack -G DEB >"$WORK/cpack.log") ||
  { cat "$WORK/cpack.log"; exit 1; }
for deb in "$BUILD_DIR"/cairn_*.deb "$BUILD_DIR"/cairn-dev_*.deb; do
  echo "package_test: $(basename "$deb"): Depends: $(dpkg-deb -f "$deb" Depends)"
done
$SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
  "$BUILD_DIR"/cairn_*.deb "$BUILD_DIR"/cairn-dev_*.deb >"$WORK/apt.log" ||
  { cat "$WORK/apt.log"; exit 1; }
unset LD_LIBRARY_PATH
/usr/bin/cairn --help >/dev/null
/usr/bin/cairn analyze "$ROOT/examples/scene.pcd" --samples 50 --json "$WORK/graph.json"
test -s "$WORK/graph.json"
test -f /usr/share/cairn/cairn_qos.xml
echo "package_test: ok (installed, ran cairn from the package, removing it)"

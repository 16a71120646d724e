#!/bin/sh
# The consumer test: cairn used as another project uses it. Installs the build in BUILD_DIR
# (default build/, made by scripts/build.sh) into a temporary prefix, builds tests/consumer
# (find_package(cairn REQUIRED), cairn::perception, cairn::reasoning, cairn::planner) against
# that prefix and runs it on examples/scene.pcd, then runs the installed `cairn` (--help, and
# `analyze` on the example) and checks that it loads cairn's libraries from the prefix.
# Exit 0 when all of this works; the failing step's error otherwise.
set -eu
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-"$ROOT/build"}
JOBS=${JOBS:-2}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/cairn-consumer.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
PREFIX=$WORK/prefix
SCENE=$ROOT/examples/scene.pcd

echo "consumer_test: installing $BUILD_DIR into $PREFIX"
cmake --install "$BUILD_DIR" --prefix "$PREFIX" >"$WORK/install.log"
cmake -S "$ROOT/tests/consumer" -B "$WORK/build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$PREFIX" >"$WORK/configure.log" || { cat "$WORK/configure.log"; exit 1; }
cmake --build "$WORK/build" -j"$JOBS" >"$WORK/build.log" || { cat "$WORK/build.log"; exit 1; }
"$WORK/build/cairn_consumer" "$SCENE"

# The installed programs, with nothing but their RPATH to find cairn's libraries.
unset LD_LIBRARY_PATH
CAIRN=$PREFIX/bin/cairn
if ldd "$CAIRN" | grep 'libcairn_' | grep -v "=> $PREFIX/" ; then
  echo "consumer_test: the installed cairn loads the libraries above from outside $PREFIX" >&2
  exit 1
fi
"$CAIRN" --help >/dev/null
"$CAIRN" analyze "$SCENE" --samples 50 --json "$WORK/graph.json"
test -s "$WORK/graph.json"
for program in cairn-perception cairn-reasoning cairn-planner; do
  "$PREFIX/bin/$program" --help >/dev/null
done
test -f "$PREFIX/share/cairn/cairn_qos.xml"
echo "consumer_test: ok (find_package(cairn) project built and ran; installed cairn ran)"

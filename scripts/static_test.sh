#!/bin/sh
# The static build check: configures BUILD_DIR (default build-static/) with
# -DBUILD_SHARED_LIBS=OFF (Release), builds everything, runs the unit and process suites
# (`ctest -L 'unit|process'`), then the consumer test against the static install
# (scripts/consumer_test.sh: find_package(cairn) links the static libraries and their private
# dependencies; the installed programs carry no libcairn_*.so). A full build, as long as the
# shared one (about 30 CPU-minutes on 2 cores); not part of .ci/run. Extra arguments go to
# the configure step. Prints each step's wall time. Exit 0 when all of it passes.
set -eu
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-"$ROOT/build-static"}
JOBS=${JOBS:-2}
step() {
  name=$1
  shift
  t0=$(date +%s)
  "$@"
  echo "static_test: $name ok in $(( $(date +%s) - t0 )) s"
}
step configure cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=OFF "$@"
step build cmake --build "$BUILD_DIR" -j"$JOBS"
step tests ctest --test-dir "$BUILD_DIR" -L 'unit|process' -j"$JOBS" --output-on-failure
step consumer env BUILD_DIR="$BUILD_DIR" JOBS="$JOBS" "$ROOT/scripts/consumer_test.sh"
echo "static_test: ok"

#!/bin/sh
# ThreadSanitizer over cairn's threaded code: the fitter's object workers (fitScene), the support
# graph's sample workers (estimateSupportGraph), the equilibrium model, the plan checker's
# sample threads and the DDS components (listener threads, workers, shutdown).
#   scripts/tsan.sh              build (clang -fsanitize=thread, build-tsan/) and run the tests
#   scripts/tsan.sh 'A|B'        only these test executables
# Fails when TSan reports a race (halt_on_error) or a test fails. Suppressions for races inside
# Debian's uninstrumented libraries, none in cairn's code: scripts/tsan.supp (docs/fuzzing.md).
set -eu
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD_DIR=${TSAN_BUILD_DIR:-"$ROOT/build-tsan"}
JOBS=${JOBS:-2}
TESTS=${1:-"^(perception_fit_test|support_graph_test|equilibrium_check_test|lp_guard_test|checker_test|dds_components_test|dds_planner_component_test|dds_shared_participant_test)$"}

"$ROOT/scripts/setup.sh"
LAUNCHER=""
if command -v ccache >/dev/null 2>&1; then LAUNCHER="-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"; fi
cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS=-fsanitize=thread -fno-omit-frame-pointer" \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only" \
  "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=thread" "-DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=thread" \
  -DCAIRN_BUILD_BENCH=OFF $LAUNCHER >/dev/null
# Set before the build: gtest_discover_tests runs each test executable when it is linked.
# Every TSan process (the tests and the component processes they start, which inherit the
# options) writes its reports to LOGS/report.<pid>: a report of a process whose exit code a
# test does not check (a component it kills) still fails the run.
LOGS="$BUILD_DIR/tsan-logs"
rm -rf "$LOGS"
mkdir -p "$LOGS"
export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1:log_path=$LOGS/report:suppressions=$ROOT/scripts/tsan.supp}
# The test executables the list names.
targets=$(echo "$TESTS" | sed 's/[\^$()]//g; s/|/ /g')
# shellcheck disable=SC2086
cmake --build "$BUILD_DIR" -j"$JOBS" --target $targets

# The executables themselves (their ctest names are the GoogleTest names, not the executables').
failed=""
rm -f "$LOGS"/report.*  # those of the discovery runs during the build
for t in $targets; do
  start=$(date +%s)
  if CAIRN_BIN_DIR="$BUILD_DIR/apps" "$BUILD_DIR/tests/$t" --gtest_brief=1 &&
     ! ls "$LOGS"/report.* >/dev/null 2>&1; then
    echo "tsan: $t passed, no report ($(( $(date +%s) - start )) s)"
  else
    for r in "$LOGS"/report.*; do [ -f "$r" ] && cat "$r" >&2 && mv "$r" "$LOGS/$t.${r##*.}"; done
    echo "tsan: $t FAILED or reported ($(( $(date +%s) - start )) s)" >&2
    failed="$failed $t"
  fi
done
if [ -n "$failed" ]; then
  echo "tsan: failed:$failed" >&2
  exit 1
fi

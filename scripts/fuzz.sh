#!/bin/sh
# Fuzzes cairn's readers with libFuzzer + ASan + UBSan (docs/fuzzing.md).
#   scripts/fuzz.sh --ci             CI: build, make the seed corpora, FUZZ_SECONDS (default 5) s
#                                    per target; fails on any finding
#   scripts/fuzz.sh [TARGET ...]     longer runs: FUZZ_RUNS executions (default 1000000) per
#                                    target (all targets when none is named), corpora kept in
#                                    FUZZ_BUILD_DIR/corpus/; FUZZ_MAX_SECONDS (default: none)
#                                    stops a target earlier
# Targets: pcd scene_json graph_json plan_json schedule_json config_json recording dds_graph
# dds_cloud dds_request schedule_intake. Findings are written to FUZZ_BUILD_DIR/findings/.
# Environment: FUZZ_BUILD_DIR (default build-fuzz/), JOBS (2), FUZZ_RSS_MB (2048: the
# process limit), FUZZ_MALLOC_MB (512: the largest single allocation an input may cause).
set -eu
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD_DIR=${FUZZ_BUILD_DIR:-"$ROOT/build-fuzz"}
JOBS=${JOBS:-2}
RSS_MB=${FUZZ_RSS_MB:-2048}
MALLOC_MB=${FUZZ_MALLOC_MB:-512}
ALL="pcd scene_json graph_json plan_json schedule_json config_json recording dds_graph dds_cloud dds_request schedule_intake"

CI=0
if [ "${1:-}" = "--ci" ]; then
  CI=1
  shift
fi
TARGETS=${*:-$ALL}

"$ROOT/scripts/setup.sh"
LAUNCHER=""
if command -v ccache >/dev/null 2>&1; then LAUNCHER="-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"; fi
start=$(date +%s)
# -O1 and line tables only: a third less compile time than -O2 -g, the same findings.
cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only" -DCAIRN_SANITIZE=ON -DCAIRN_FUZZ=ON \
  -DCAIRN_BUILD_TESTS=OFF -DCAIRN_BUILD_BENCH=OFF $LAUNCHER >/dev/null
bins=""
for t in $TARGETS; do bins="$bins fuzz_$t"; done
# shellcheck disable=SC2086
cmake --build "$BUILD_DIR" -j"$JOBS" --target cairn_fuzz_seeds $bins
echo "fuzz: built in $(( $(date +%s) - start )) s"

# As scripts/test.sh --sanitize: two checks are off for Debian's libraries, not ours.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0:alloc_dealloc_mismatch=0:new_delete_type_mismatch=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
SEEDS="$BUILD_DIR/seeds"
rm -rf "$SEEDS"
"$BUILD_DIR/fuzz/cairn_fuzz_seeds" "$SEEDS"
mkdir -p "$BUILD_DIR/findings"

if [ "$CI" = 1 ]; then
  LIMIT="-max_total_time=${FUZZ_SECONDS:-5}"
else
  LIMIT="-runs=${FUZZ_RUNS:-1000000}"
  if [ -n "${FUZZ_MAX_SECONDS:-}" ]; then LIMIT="$LIMIT -max_total_time=$FUZZ_MAX_SECONDS"; fi
fi
failed=""
printf '%-16s %10s %6s %7s %7s %7s %6s %7s\n' target execs s exec/s cov ft corpus rss_mb
for t in $TARGETS; do
  t0=$(date +%s)
  corpus="$BUILD_DIR/corpus/$t"
  mkdir -p "$corpus"
  log="$BUILD_DIR/findings/$t.log"
  if "$BUILD_DIR/fuzz/fuzz_$t" "$corpus" "$SEEDS/$t" $LIMIT -rss_limit_mb="$RSS_MB" \
    -malloc_limit_mb="$MALLOC_MB" -timeout=20 -max_len=65536 -print_final_stats=1 \
    -artifact_prefix="$BUILD_DIR/findings/$t-" >"$log" 2>&1; then
    status=""
  else
    status="  FAILED (see $log)"
    failed="$failed $t"
  fi
  secs=$(( $(date +%s) - t0 ))
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  rss=$(sed -n 's/^stat::peak_rss_mb: *//p' "$log" | tail -1)
  last=$(grep -E '^#[0-9]+' "$log" | tail -1)
  cov=$(echo "$last" | sed -n 's/.* cov: \([0-9]*\).*/\1/p')
  ft=$(echo "$last" | sed -n 's/.* ft: \([0-9]*\).*/\1/p')
  corp=$(echo "$last" | sed -n 's/.* corp: \([0-9]*\).*/\1/p')
  printf '%-16s %10s %6s %7s %7s %7s %6s %7s%s\n' "$t" "${execs:-?}" "$secs" "${rate:-?}" \
    "${cov:-?}" "${ft:-?}" "${corp:-?}" "${rss:-?}" "$status"
done
echo "fuzz: total $(( $(date +%s) - start )) s"
if [ -n "$failed" ]; then
  echo "fuzz: findings in:$failed" >&2
  exit 1
fi

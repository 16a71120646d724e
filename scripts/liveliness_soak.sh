#!/bin/bash
# The liveliness soak of issue 22: cairn-perception (never writing: no camera on its topic),
# cairn-reasoning and cairn-planner run healthy for SECONDS s (default 600) with a Cyclone DDS
# participant on the domain (tests/interop/cyclone_peer, reading the result topics) - no
# upstream_lost may appear; then perception and reasoning are killed with SIGKILL one after the
# other and a new reasoning started: prints each report and its time after the kill.
#   scripts/liveliness_soak.sh [BUILD_DIR] [SECONDS]
set -eu
BUILD=${1:-build}
SECONDS_=${2:-600}
DOMAIN=${DOMAIN:-169}
PREFIX=soak_$$
OUT=$(mktemp -d /tmp/cairn_liveliness_soak.XXXXXX)
A=(--domain "$DOMAIN" --profile cairn_loopback --prefix "$PREFIX")
now_ms() { date +%s%3N; }
# ms from $1 (ms since the epoch) to the first line of event $3 about topic $4 (relative) in
# log $2 (waits up to 30 s)
report_ms() {
  for _ in $(seq 300); do
    t=$(grep "\"event\":\"$3\"" "$2" | grep "\"topic\":\"rt/$PREFIX/$4\"" | head -1 | python3 -c '
import json, sys, datetime
l = sys.stdin.read().strip()
if l:
    t = datetime.datetime.strptime(json.loads(l)["time"], "%Y-%m-%dT%H:%M:%S.%fZ")
    print(int(t.replace(tzinfo=datetime.timezone.utc).timestamp() * 1000))')
    if [ -n "$t" ]; then echo $((t - $1)); return; fi
    sleep 0.1
  done
  echo "none"
}
"$BUILD/apps/cairn-perception" "${A[@]}" --topic "rt/$PREFIX/no_camera" 2> "$OUT/perception.log" &
P=$!
"$BUILD/apps/cairn-reasoning" "${A[@]}" 2> "$OUT/reasoning.log" &
R=$!
"$BUILD/apps/cairn-planner" "${A[@]}" 2> "$OUT/planner.log" &
L=$!
PEER=""
if [ -x "$BUILD/tests/interop/cyclone_peer" ]; then
  "$BUILD/tests/interop/cyclone_peer" --domain "$DOMAIN" --prefix "$PREFIX" --read "$OUT/peer.json" \
    --timeout "$((SECONDS_ + 30))" 2> "$OUT/peer.log" &
  PEER=$!
else
  echo "no cyclone_peer in $BUILD: the foreign participant is missing" >&2
fi
trap 'kill -9 $P $R $L $PEER 2>/dev/null || true' EXIT
echo "healthy run: $SECONDS_ s (logs in $OUT)"
sleep "$SECONDS_"
echo "false alarms: reasoning $(grep -c '"event":"upstream_lost"' "$OUT/reasoning.log" || true), planner $(grep -c '"event":"upstream_lost"' "$OUT/planner.log" || true)"
t=$(now_ms); kill -9 $P
echo "perception killed -> reasoning upstream_lost after $(report_ms "$t" "$OUT/reasoning.log" upstream_lost support_graph) ms"
echo "perception killed -> planner upstream_lost after $(report_ms "$t" "$OUT/planner.log" upstream_lost support_graph) ms"
t=$(now_ms); kill -9 $R
echo "reasoning killed -> planner upstream_lost after $(report_ms "$t" "$OUT/planner.log" upstream_lost removal_plan) ms"
"$BUILD/apps/cairn-reasoning" "${A[@]}" 2> "$OUT/reasoning2.log" &
R=$!
sleep 8  # past the dead participants' 5 s lease
echo "planner: upstream_lost $(grep -c '"event":"upstream_lost"' "$OUT/planner.log" || true) (2 expected: graph, plan), upstream_alive $(grep -c '"event":"upstream_alive"' "$OUT/planner.log" || true) (3 expected: graph, plan, new plan)"
echo "reasoning: upstream_lost $(grep -c '"event":"upstream_lost"' "$OUT/reasoning.log" || true) (1 expected), upstream_alive $(grep -c '"event":"upstream_alive"' "$OUT/reasoning.log" || true) (1 expected)"
kill -TERM $R $L ${PEER:+$PEER} 2>/dev/null || true
wait $R $L 2>/dev/null || true
trap - EXIT

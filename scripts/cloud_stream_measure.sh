#!/bin/bash
# Organized 640 x 480 clouds from another vendor over UDP into cairn-perception: the Cyclone DDS
# peer (tests/interop/cyclone_peer) publishes the synthetic test scene's Kinect cloud best effort
# at RATE Hz for SECONDS s to a cairn-perception on the UDP-only profile (cairn_udp: nothing over
# shared memory). Prints what arrived (clouds_received), what was processed (graphs_published;
# the one-cloud slot keeps the latest, the rest are clouds_superseded), what was lost
# (clouds_lost, datagrams_dropped), the kernel's UDP receive-buffer errors meanwhile, and
# perception's resident memory every 5 s (flat: no queue grows).
#   scripts/cloud_stream_measure.sh [BUILD_DIR] [RATE] [SECONDS]
set -eu
BUILD=${1:-build}
RATE=${2:-30}
SECONDS_=${3:-60}
DOMAIN=${DOMAIN:-168}
PREFIX=measure_$$
OUT=$(mktemp -d /tmp/cairn_cloud_stream.XXXXXX)
PEER=$BUILD/tests/interop/cyclone_peer
for b in "$PEER" "$BUILD/tests/interop/write_cloud_file" "$BUILD/apps/cairn-perception"; do
  [ -x "$b" ] || { echo "missing $b (build the targets cyclone_peer write_cloud_file cairn-perception)" >&2; exit 2; }
done
echo "kernel: net.core.rmem_max=$(cat /proc/sys/net/core/rmem_max) net.core.wmem_max=$(cat /proc/sys/net/core/wmem_max)"
"$BUILD/tests/interop/write_cloud_file" "$OUT/cloud.bin"
rcvbuf() { awk '/^Udp:/ {n++; if (n == 2) print $6}' /proc/net/snmp; }
before=$(rcvbuf)
"$BUILD/apps/cairn-perception" --domain "$DOMAIN" --profile cairn_udp --prefix "$PREFIX" \
  --topic "rt/$PREFIX/cloud" --iterations 100 --samples 40 2> "$OUT/perception.log" &
PID=$!
trap 'kill $PID 2>/dev/null || true' EXIT
COUNT=$(awk "BEGIN {print int($RATE * $SECONDS_)}")
"$PEER" --domain "$DOMAIN" --prefix "$PREFIX" --cloud "$OUT/cloud.bin" --count "$COUNT" \
  --rate "$RATE" --timeout 30 2> "$OUT/peer.log" &
PEER_PID=$!
echo "t_s rss_kib"
t=0
while kill -0 $PEER_PID 2>/dev/null; do
  echo "$t $(awk '/^VmRSS/ {print $2}' /proc/$PID/status)"
  sleep 5
  t=$((t + 5))
done
wait $PEER_PID || true
sleep 3  # the last cloud's processing
echo "$t $(awk '/^VmRSS/ {print $2}' /proc/$PID/status) (end)"
kill -TERM $PID
wait $PID || true
trap - EXIT
after=$(rcvbuf)
cat "$OUT/peer.log"
grep '"event":"stopped"' "$OUT/perception.log" | python3 -c '
import json, sys
s = json.loads(sys.stdin.read())
for k in ["clouds_received", "graphs_published", "clouds_superseded", "clouds_rejected",
          "clouds_lost", "datagrams_dropped", "scenes_failed"]:
    print(f"{k:18} {s[k]}")'
echo "published          $COUNT"
echo "kernel RcvbufErrors +$((after - before)) (all UDP sockets of the host)"
echo "logs: $OUT"

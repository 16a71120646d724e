#!/bin/sh
# Checks that two builds of the PCD reader load the same clouds: runs cairn_pcd_digest (width,
# height, points and FNV-1a digests of the point, colour and label arrays, or the error) of
# BUILD_A and BUILD_B over the files (default: every mOSD scene and the example) and diffs them.
#   scripts/compare_pcd_loads.sh BUILD_A BUILD_B [FILE.pcd ...]
set -eu
ROOT=$(cd "$(dirname "$0")/.." && pwd)
[ $# -ge 2 ] || { echo "usage: $0 BUILD_A BUILD_B [FILE.pcd ...]" >&2; exit 2; }
A=$1
B=$2
shift 2
if [ $# -eq 0 ]; then
  set -- $(find "$ROOT/../shared/datasets/mosd" -name '*.pcd' 2>/dev/null | sort) "$ROOT"/examples/*.pcd
fi
out=$(mktemp -d)
"$A/apps/cairn_pcd_digest" "$@" >"$out/a.txt" || true
"$B/apps/cairn_pcd_digest" "$@" >"$out/b.txt" || true
if diff "$out/a.txt" "$out/b.txt"; then
  echo "compare_pcd_loads: $(wc -l <"$out/a.txt") files load to the same clouds"
  rm -rf "$out"
else
  echo "compare_pcd_loads: the builds differ (above)" >&2
  rm -rf "$out"
  exit 1
fi

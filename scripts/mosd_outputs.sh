#!/bin/sh
# mosd_outputs.sh CAIRN OUT [DATASET]: writes the fit, support graph (with every sample's edges)
# of both posteriors and removal plan of every scene of the mOSD dataset (default
# ../shared/datasets/mosd: learn/ and test/, 62 scenes) as JSON into
# OUT/NAME.{fit,graph,graph-rest,plan}.json (graph: prob, graph-rest: prob-rest, the default of
# plan), with run times removed, so that two builds can be compared with `diff -r OUT1 OUT2`
# (behaviour unchanged by a refactor). NAME.exit holds the four exit codes. Default options, seed 1, 2 threads. Exit 2 when CAIRN
# or the dataset is missing.
set -eu
ROOT=$(cd "$(dirname "$0")/.." && pwd)
CAIRN=${1:?usage: mosd_outputs.sh CAIRN OUT [DATASET]}
OUT=${2:?usage: mosd_outputs.sh CAIRN OUT [DATASET]}
DATASET=${3:-"$ROOT/../shared/datasets/mosd"}
[ -x "$CAIRN" ] || { echo "mosd_outputs: $CAIRN is not a program" >&2; exit 2; }
[ -d "$DATASET" ] || { echo "mosd_outputs: no dataset at $DATASET" >&2; exit 2; }
mkdir -p "$OUT"
# Keys that hold run times or memory (they differ between any two runs).
strip_times() {
  python3 -c '
import json, re, sys
TIMING = re.compile(r"(^|_)(seconds|ms|time|times|cpu|wall|elapsed|duration|rss)(_|$)")
def clean(v):
    if isinstance(v, dict):
        # "source" is the input path: only its file name is compared.
        return {k: (x.rsplit("/", 1)[-1] if k == "source" and isinstance(x, str) else clean(x))
                for k, x in v.items() if not TIMING.search(k)}
    if isinstance(v, list):
        return [clean(x) for x in v]
    return v
path = sys.argv[1]
with open(path) as f:
    data = json.load(f)
with open(path, "w") as f:
    json.dump(clean(data), f, indent=1, sort_keys=True)
' "$1"
}
count=0
for pcd in "$DATASET"/learn/*.pcd "$DATASET"/test/*.pcd; do
  [ -f "$pcd" ] || continue
  name=$(basename "$pcd" .pcd)
  # Each command's exit code goes to NAME.exit (plan exits 1 when no safe plan exists).
  rc=0; "$CAIRN" fit "$pcd" --seed 1 --threads 2 --json "$OUT/$name.fit.json" >/dev/null 2>&1 || rc=$?
  echo "fit $rc" >"$OUT/$name.exit"
  rc=0; "$CAIRN" analyze "$pcd" --method prob --seed 1 --threads 2 --with-samples \
    --json "$OUT/$name.graph.json" >/dev/null 2>&1 || rc=$?
  echo "analyze $rc" >>"$OUT/$name.exit"
  rc=0; "$CAIRN" analyze "$pcd" --method prob-rest --seed 1 --threads 2 --with-samples \
    --json "$OUT/$name.graph-rest.json" >/dev/null 2>&1 || rc=$?
  echo "analyze-rest $rc" >>"$OUT/$name.exit"
  rc=0; "$CAIRN" plan "$pcd" --seed 1 --threads 2 --json "$OUT/$name.plan.json" >/dev/null 2>&1 || rc=$?
  echo "plan $rc" >>"$OUT/$name.exit"
  for f in "$OUT/$name".*.json; do [ -f "$f" ] && strip_times "$f"; done
  count=$((count + 1))
done
echo "mosd_outputs: $count scenes -> $OUT" >&2

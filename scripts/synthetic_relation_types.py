#!/usr/bin/env python3
"""Recall of each support method per relation type on a synthetic set (`cairn synth`).

Usage: scripts/synthetic_relation_types.py EVAL.json SET_DIR
  EVAL.json  written by `cairn eval --json` on SET_DIR (per-scene edges of each method)
  SET_DIR    the set: support.json and NAME.json (true primitives, world frame W, +z up)

Each true direct edge SUPP(A, B) gets a type from the true world poses:
  table       A is the table
  from below  A's highest point is not above B's centre (B rests on A)
  top-down    A's lowest point is not below B's centre (A on top of B holds B, e.g. an overhang)
  lateral     otherwise (B leans against A, or A beside B holds it)
"(mutual)" marks edges whose reverse is also true (top-down holds: the holder rests on what it
holds). Each type is also split by visibility: "<500 pts" when the smaller number of visible
points of A and B (of B alone for the table) is below 500. Printed per method: recall (P > 0.5)
and the mean P over the true edges of the type.
"""
import collections
import json
import math
import os
import sys

METHODS = ["steq", "steq-sp", "prob", "prob-rest"]


def rotation(q):  # (w, x, y, z) -> 3x3 rows
    w, x, y, z = q
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def z_range(p):
    c = p["center"][2]
    if p["type"] == "sphere":
        h = p["radius"]
    elif p["type"] == "cylinder":
        az = abs(p["axis"][2])
        h = az * p["height"] / 2 + p["radius"] * math.sqrt(max(0.0, 1 - az * az))
    else:
        r = rotation(p["quaternion"])
        h = sum(abs(r[2][i]) * p["size"][i] / 2 for i in range(3))
    return c - h, c + h


def edge_type(a, b, world):
    if a == "table":
        return "table"
    a_low, a_high = z_range(world[a])
    b_centre = world[b]["center"][2]
    if a_high <= b_centre:
        return "from below"
    if a_low >= b_centre:
        return "top-down"
    return "lateral"


def main():
    if len(sys.argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    evaluation = json.load(open(sys.argv[1]))
    root = sys.argv[2]
    truth = json.load(open(os.path.join(root, "support.json")))["scenes"]
    stats = collections.defaultdict(collections.Counter)
    for name, scene in evaluation["scenes"].items():
        info = json.load(open(os.path.join(root, name + ".json")))
        world = {o["id"]: o["primitive"] for o in info["scene_world"]["objects"]}
        visible = {int(k): v for k, v in info["visible_points"].items()}
        edges = {(a, b) for a, b in truth[name]["support"]}
        for a, b in edges:
            kind = edge_type(a, b, world)
            if a != "table" and (b, a) in edges:
                kind += " (mutual)"
            few = (visible[b] if a == "table" else min(visible[a], visible[b])) < 500
            for m in METHODS:
                if m not in scene:
                    continue
                p = {(x, y): q for x, y, q in scene[m]["edges"]}.get((a, b), 0.0)
                for key in (kind, kind + (", <500 pts" if few else ", >=500 pts")):
                    c = stats[(m, key)]
                    c["n"] += 1
                    c["tp"] += p > 0.5
                    c["p"] += p
    kinds = sorted({k for _, k in stats})
    methods = [m for m in METHODS if any((m, k) in stats for k in kinds)]
    print("%-32s %5s  %s" % ("true edge type", "edges", "  ".join("%-17s" % m for m in methods)))
    print("%-32s %5s  %s" % ("", "", "  ".join("%-17s" % "recall / mean P" for _ in methods)))
    for k in kinds:
        cells = []
        for m in methods:
            c = stats[(m, k)]
            cells.append("%.3f / %.3f    " % (c["tp"] / c["n"], c["p"] / c["n"]) if c["n"] else "-")
        print("%-32s %5d  %s" % (k, stats[(methods[0], k)]["n"], "  ".join(cells)))
    return 0


if __name__ == "__main__":
    sys.exit(main())

#pragma once
/// @file
/// Writers and reader of the support graph.
///
/// JSON, format "cairn-support-graph/1":
///   {"format": "cairn-support-graph/1",
///    "method": "prob" | "prob-rest" | "steq" | "steq-sp",  // prob: Monte Carlo over the
///                                             // distributions; prob-rest: conditioned on the
///                                             // scene standing (support_graph.h)
///    "sample_method": "steq" | "steq-sp",     // the analysis of each sample
///    "samples": m, "seed": s (unsigned 64-bit), "failed_samples": n, "lp_failures": n,
///    "standing": {"conditioned": bool, "drawn": N, "stood": K,   // prob-rest only
///                 "acceptance": K / N, "effective_samples": E,
///                 "stood_as_drawn": K0, "redraws": R, "repair_analyses": A},  // optional
///    "sample_draws": [draw index of each sample, ascending],      // prob-rest only
///    "sample_redraws": [[[id, attempt], ...], ...],  // prob-rest, optional: per sample its
///                                             // redrawn objects (standing_draw.h)
///    "objects": [ids],
///    "scene": <cairn-probabilistic-scene/1: table, gravity and the object distributions>,
///    "edges": [{"supporter": A, "supported": B, "p": P, "count": c}, ...],  // table: A = 1
///    "warnings": [..],
///    "sample_edges": [[[A, B], ...], ...]}    // optional: per sample i its edges (each one
///                                             // of "edges"; kept as indices into them)
/// Graphviz DOT: one node per object ("table" for the table, drawn at the bottom), one edge
/// supporter -> supported per edge with label p and pen width 0.5 + 4.5 p.
/// Files written before prob-rest (no "standing") read as before; readers ignore fields they do
/// not know.

#include <nlohmann/json.hpp>
#include <string>

#include "cairn/core/json.h"
#include "cairn/reasoning/support_graph.h"

namespace cairn::reasoning {
using cairn::toJson;  // core's overloads stay visible beside this library's

/// The JSON document; `include_samples` adds "sample_edges".
nlohmann::json toJson(const SupportGraph& graph, bool include_samples = false);

/// Reads a "cairn-support-graph/1" document.
/// @throws InputError naming the field when it is malformed, of another format, names
///         objects that are not in "objects" (or the table as supported), or a sample has an
///         edge that is not among "edges" or repeats one.
SupportGraph supportGraphFromJson(const nlohmann::json& j);

/// The Graphviz DOT text.
std::string toDot(const SupportGraph& graph);

}  // namespace cairn::reasoning

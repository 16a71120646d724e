#pragma once
/// @file
/// Support hypotheses as probabilities: what a support graph states (SupportGraph::
/// probabilities()) and what the evaluation scores (cairn/eval/support_metrics.h).

#include <map>
#include <utility>

namespace cairn::reasoning {

/// P(SUPP(A, B)) per ordered pair (supporter, supported), object ids (the table is kTableId);
/// absent pairs have P = 0.
using SupportProbabilities = std::map<std::pair<int, int>, double>;

}  // namespace cairn::reasoning

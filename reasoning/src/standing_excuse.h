#pragma once
// The standing posterior's robust condition (support_graph.h, SupportGraphOptions::
// fit_error_prior): which objects a draw excuses from the condition that they are at rest.
//
// The observation "object o is at rest" is explained by o's draw with probability 1 - eps, and
// with probability eps (the fit error prior) o's fit cannot represent it at all (a wrong
// primitive or extent, a segmentation error, physics the model lacks), in which case o's rest
// says nothing about its draw. With e_o the latent "o's fit is in error", the posterior is
// P(x, e | at rest) ∝ P(x) prod_o [eps if e_o else (1 - eps) c_o(x_o)]; where each object's rest
// is decided by its own draw (the per-object argument of support_graph.h), e_o's marginal is
// P(e_o) = eps / (eps + (1 - eps) r_o) with r_o = P(c_o), the object's prior probability of being
// at rest, estimated by its share among the pilot's draws as drawn. A draw draws every e_o first
// (from a stream of its own), then conditions the objects not excused. eps = 0 is the limit
// eps -> 0: objects at rest in none of the pilot's draws are excused in every draw, all others
// in none (the rule before the fit error prior).
#include <cstdint>
#include <utility>
#include <vector>

namespace cairn::reasoning::detail {

/// Per object: its id and the probability that a draw excuses it (ascending ids; objects never
/// excused are absent).
using ExcuseProbabilities = std::vector<std::pair<int, double>>;

/// P(e_o) for each object of `at_rest` ((id, pilot draws in which it is at rest as drawn),
/// ascending ids) over `analysed` pilot draws (> 0), with the fit error prior `eps` in [0, 1).
ExcuseProbabilities excuseProbabilities(const std::vector<std::pair<int, int>>& at_rest,
                                        int analysed, double eps);

/// The objects draw `draw` excuses (ascending ids): an object with probability 1 always, one
/// with probability p when the uniform of its stream objectRedrawSeed(seed, draw, id, 0) (attempt
/// 0, which no redraw uses; standing_draw.h) is below p.
std::vector<int> excusedObjects(const ExcuseProbabilities& p, std::uint64_t seed, int draw);

}  // namespace cairn::reasoning::detail

#pragma once
/// @file
/// The sampled scenes of the standing-scene posterior ("prob-rest", support_graph.h): draw d of
/// the reach prior, with some objects redrawn.
///
/// Draw d is ProbabilisticScene::sample(Rng(splitSeed(seed, d)), true): every fitted object
/// from one stream, with the reach alternatives. The posterior's repair (support_graph.h)
/// replaces an object that is not at rest by a fresh draw of that object alone; its a-th
/// redraw (a >= 1) is PrimitiveDistribution::sample(Rng(objectRedrawSeed(seed, d, id, a)),
/// true), a stream of its own, so a sample is reproduced from (d, its redraws) without
/// repeating the analyses that chose them.

#include <cstdint>
#include <vector>

#include "cairn/core/scene.h"
#include "cairn/perception/probabilistic_scene.h"

namespace cairn::reasoning {

/// One object of a sample that is not the draw's own: its attempt-th redraw.
struct ObjectRedraw {
  int object = 0;   ///< object id
  int attempt = 1;  ///< >= 1

  bool operator==(const ObjectRedraw& o) const {
    return object == o.object && attempt == o.attempt;
  }
};

/// Seed of object `id`'s attempt-th redraw in draw `draw` (see the file comment). Attempt 0,
/// which no redraw uses, seeds whether the draw excuses the object from the condition
/// (SupportGraphOptions::fit_error_prior).
std::uint64_t objectRedrawSeed(std::uint64_t seed, int draw, int id, int attempt);

/// Object `id`'s attempt-th redraw in draw `draw`: `distribution` sampled with the reach
/// alternatives from the stream objectRedrawSeed(seed, draw, id, attempt).
Primitive redrawObject(const perception::PrimitiveDistribution& distribution, std::uint64_t seed,
                       int draw, int id, int attempt);

/// Draw `draw` of `scene`'s reach prior with the objects in `redraws` (ids of fitted objects,
/// each at most once) replaced by their redraws.
/// @throws InputError when a redraw names no fitted object, repeats one or has attempt < 1.
Scene standingDraw(const perception::ProbabilisticScene& scene, std::uint64_t seed, int draw,
                   const std::vector<ObjectRedraw>& redraws);

}  // namespace cairn::reasoning

#include "cairn/reasoning/standing_draw.h"

#include <string>

#include "cairn/core/error.h"
#include "cairn/core/random.h"

namespace cairn::reasoning {

std::uint64_t objectRedrawSeed(std::uint64_t seed, int draw, int id, int attempt) {
  // Distinct from every draw's stream splitSeed(seed, d): two more levels of splitting.
  const std::uint64_t d = splitSeed(seed, static_cast<std::uint64_t>(draw));
  return splitSeed(splitSeed(d, static_cast<std::uint64_t>(static_cast<std::uint32_t>(id))),
                   static_cast<std::uint64_t>(attempt));
}

Primitive redrawObject(const perception::PrimitiveDistribution& distribution, std::uint64_t seed,
                       int draw, int id, int attempt) {
  Rng own(objectRedrawSeed(seed, draw, id, attempt));
  return distribution.sample(own, true);
}

Scene standingDraw(const perception::ProbabilisticScene& scene, std::uint64_t seed, int draw,
                   const std::vector<ObjectRedraw>& redraws) {
  Rng rng(splitSeed(seed, static_cast<std::uint64_t>(draw)));
  Scene s = scene.sample(rng, true);
  std::vector<bool> done(s.objects.size(), false);
  for (const ObjectRedraw& r : redraws) {
    throwInputErrorUnless(r.attempt >= 1, "standing draw: object " + std::to_string(r.object) +
                                              " has redraw attempt " +
                                              std::to_string(r.attempt) + " (must be >= 1)");
    const int k = s.indexOf(r.object);  // s holds the fitted objects only
    throwInputErrorUnless(k >= 0, "standing draw: redrawn object " + std::to_string(r.object) +
                                      " is not a fitted object of the scene");
    const perception::ObjectDistribution* dist = nullptr;
    for (const perception::ObjectDistribution& o : scene.objects) {
      if (o.fit && o.id == r.object) dist = &o;
    }
    throwInputErrorUnless(!done[k], "standing draw: object " + std::to_string(r.object) +
                                        " is redrawn twice");
    done[k] = true;
    s.objects[k].primitive = redrawObject(dist->distribution, seed, draw, r.object, r.attempt);
  }
  return s;
}

}  // namespace cairn::reasoning

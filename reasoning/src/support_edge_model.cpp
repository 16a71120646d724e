#include "cairn/reasoning/support_edge_model.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

#include "cairn/core/error.h"
#include "cairn/core/precondition.h"
#include "cairn/core/scene.h"
#include "cairn/reasoning/contact_detector.h"

namespace cairn::reasoning {
namespace {

struct MaskPairHash {
  std::size_t operator()(const std::pair<ObjectMask, ObjectMask>& k) const {
    std::uint64_t h = k.first * 0x9E3779B97F4A7C15ull;
    h ^= (k.second + 0x632BE59BD9B4E019ull) * 0xBF58476D1CE4E5B9ull;
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

// The queries for one group: samples merged into classes by their support structure restricted
// to the group, edges bit-sliced over classes.
class SupportEdgeView final : public StabilityView {
 public:
  SupportEdgeView(ObjectMask group, const std::vector<ObjectMask>& supporters_of_sample_flat,
                  const std::vector<ObjectMask>& not_motionless, int n)
      : group_(group), n_(n) {
    const int m = static_cast<int>(not_motionless.size());
    // Classes: identical (supporters within the group, not-motionless within the group).
    std::map<std::vector<ObjectMask>, int> class_of;
    std::vector<int> sample_class(m);
    std::vector<std::vector<ObjectMask>> class_keys;
    for (int s = 0; s < m; ++s) {
      std::vector<ObjectMask> key;
      key.reserve(n + 1);
      for (int o = 0; o < n; ++o) {
        key.push_back((group & objectBit(o)) ? supporters_of_sample_flat[s * n + o] & group : 0);
      }
      key.push_back(not_motionless[s] & group);
      auto [it, fresh] = class_of.emplace(key, static_cast<int>(class_keys.size()));
      if (fresh) {
        class_keys.push_back(key);
        weights_.push_back(0);
      }
      ++weights_[it->second];
      sample_class[s] = it->second;
    }
    const int classes = static_cast<int>(class_keys.size());
    words_ = (classes + 63) / 64;
    // Bit-sliced structure: per object its base row and, per supporter, the classes with the edge.
    base_.assign(static_cast<std::size_t>(n) * words_, 0);
    in_edges_.resize(n);
    for (int c = 0; c < classes; ++c) {
      const auto& key = class_keys[c];
      const std::uint64_t bit = std::uint64_t{1} << (c % 64);
      for (int o = 0; o < n; ++o) {
        if (key[n] & objectBit(o)) base_[static_cast<std::size_t>(o) * words_ + c / 64] |= bit;
        for (ObjectMask sup = key[o]; sup; sup &= sup - 1) {
          const int a = __builtin_ctzll(sup);
          auto& edges = in_edges_[o];
          auto it = std::find_if(edges.begin(), edges.end(),
                                 [a](const InEdge& e) { return e.from == a; });
          if (it == edges.end()) {
            edges.push_back({a, std::vector<std::uint64_t>(words_, 0)});
            it = edges.end() - 1;
          }
          it->classes[c / 64] |= bit;
        }
      }
    }
    for (int o = 0; o < n; ++o) {
      for (const auto& e : in_edges_[o]) supporters_[o] |= objectBit(e.from);
    }
  }

  ObjectMask group() const override { return group_; }
  const std::vector<int>& classWeights() const override { return weights_; }

  const InstabilityMap& unstable(ObjectMask present, ObjectMask fixed) override {
    auto key = std::make_pair(present, fixed);
    auto it = cache_.find(key);
    if (it != cache_.end()) return it->second;
    return cache_.emplace(key, compute(present, fixed)).first->second;
  }

 private:
  struct InEdge {
    int from;
    std::vector<std::uint64_t> classes;
  };

  InstabilityMap compute(ObjectMask present, ObjectMask fixed) {
    const ObjectMask movable = present & ~fixed & group_;
    const ObjectMask removed = group_ & ~present;
    const int w = words_;
    fall_.assign(static_cast<std::size_t>(n_) * w, 0);
    auto row = [&](int o) { return fall_.data() + static_cast<std::size_t>(o) * w; };
    // Sources: not motionless in the full scene, or a supporter taken away.
    ObjectMask candidates = 0;
    for (ObjectMask mv = movable; mv; mv &= mv - 1) {
      const int o = __builtin_ctzll(mv);
      std::uint64_t* f = row(o);
      const std::uint64_t* b = base_.data() + static_cast<std::size_t>(o) * w;
      bool any = false;
      for (int k = 0; k < w; ++k) {
        f[k] = b[k];
        any |= f[k] != 0;
      }
      if (supporters_[o] & removed) {
        for (const auto& e : in_edges_[o]) {
          if (!(removed & objectBit(e.from))) continue;
          for (int k = 0; k < w; ++k) {
            f[k] |= e.classes[k];
            any |= e.classes[k] != 0;
          }
        }
      }
      if (any) candidates |= objectBit(o);
    }
    // Propagate along support chains among the movable objects (least fixed point).
    bool changed = candidates != 0;
    while (changed) {
      changed = false;
      for (ObjectMask mv = movable; mv; mv &= mv - 1) {
        const int o = __builtin_ctzll(mv);
        if (!(supporters_[o] & candidates)) continue;
        std::uint64_t* f = row(o);
        for (const auto& e : in_edges_[o]) {
          if (!(candidates & objectBit(e.from))) continue;
          const std::uint64_t* fa = row(e.from);
          for (int k = 0; k < w; ++k) {
            const std::uint64_t add = fa[k] & e.classes[k] & ~f[k];
            if (add) {
              f[k] |= add;
              changed = true;
              candidates |= objectBit(o);
            }
          }
        }
      }
    }
    InstabilityMap out;
    out.words = w;
    for (ObjectMask mv = candidates; mv; mv &= mv - 1) {
      const int o = __builtin_ctzll(mv);
      out.objects |= objectBit(o);
      out.rows.insert(out.rows.end(), row(o), row(o) + w);
    }
    return out;
  }

  ObjectMask group_;
  int n_;
  int words_ = 1;
  std::vector<int> weights_;
  std::vector<std::uint64_t> base_;
  std::vector<std::vector<InEdge>> in_edges_;
  ObjectMask supporters_[kMaxStabilityObjects] = {};
  std::vector<std::uint64_t> fall_;
  std::unordered_map<std::pair<ObjectMask, ObjectMask>, InstabilityMap, MaskPairHash> cache_;
};

}  // namespace

SampleSupport sampleSupportOf(const SupportRelation& relation) {
  SampleSupport out;
  for (const SupportEdge& e : relation.edges) {
    out.edges.emplace_back(e.supporter, e.supported);
    if (e.kind == SupportEdge::Kind::kBottomUp && e.supporter != kTableId) {
      out.rests_on.emplace_back(e.supporter, e.supported);
    }
  }
  for (const ObjectSupport& o : relation.objects) {
    if (o.fixed) continue;
    if (o.floating || (o.motionless_known && !o.motionless)) out.not_motionless.push_back(o.id);
  }
  return out;
}

SupportEdgeModel supportEdgeModelOf(const SupportGraph& graph) {
  const std::string what = "support graph";
  throwInputErrorUnless(!graph.objects.empty(), what + ": the scene has no (fitted) objects");
  throwInputErrorUnless(!graph.sample_edges.empty(),
                        what + ": no per-sample edges (the removal planner needs them; write the "
                               "graph with `cairn analyze --json OUT --with-samples`)");
  throwInputErrorUnless(static_cast<int>(graph.sample_edges.size()) == graph.samples,
                        what + ": per-sample edges for " +
                            std::to_string(graph.sample_edges.size()) + " samples, but " +
                            std::to_string(graph.samples) + " samples");
  // Resting pairs from the mean scene's bottom-up contacts.
  std::vector<std::pair<int, int>> rests_on;
  const Scene mean = graph.probabilistic ? graph.scene.meanScene() : graph.scene.bestScene();
  const double g = mean.gravity.norm();
  if (!mean.objects.empty() && g > 0.0) {
    for (const Contact& c : findContacts(mean)) {
      if (c.body_a == kTableId || c.body_b == kTableId) continue;
      const double up = -c.normal.dot(mean.gravity) / g;  // normal from body_a into body_b
      if (up >= std::sqrt(0.5)) rests_on.emplace_back(c.body_a, c.body_b);
      if (up <= -std::sqrt(0.5)) rests_on.emplace_back(c.body_b, c.body_a);
    }
  }
  std::vector<SampleSupport> samples;
  throwInputErrorUnless(graph.sample_edges.edgeBound() <= graph.edges.size(),
                        what + ": a sample's edge is outside the edge list");
  // A failed sample has weight 0. A sample without edges is not failed as such: in a scene
  // where nothing holds an object up (a lone object seen floating) every sample may be empty.
  const std::vector<double> weights = graph.sampleWeights();
  for (std::size_t i = 0; i < graph.sample_edges.size(); ++i) {
    if (i >= weights.size() || weights[i] == 0.0) continue;  // a failed sample
    SampleSupport s;
    s.edges = graph.sampleEdgePairs(i);
    const auto& edges = s.edges;
    for (int id : graph.objects) {
      const bool supported = std::any_of(edges.begin(), edges.end(),
                                         [id](const auto& e) { return e.second == id; });
      if (!supported) s.not_motionless.push_back(id);
    }
    s.rests_on = rests_on;
    samples.push_back(std::move(s));
  }
  throwInputErrorUnless(!samples.empty(), what + ": every sample failed");
  return SupportEdgeModel(graph.objects, std::move(samples));
}

SupportEdgeModel::SupportEdgeModel(std::vector<int> object_ids, std::vector<SampleSupport> samples)
    : ids_(std::move(object_ids)), samples_(std::move(samples)) {
  throwInputErrorUnless(!ids_.empty(), "support-edge model: the scene has no objects");
  throwInputErrorUnless(static_cast<int>(ids_.size()) <= kMaxStabilityObjects,
                        "support-edge model: " + std::to_string(ids_.size()) +
                            " objects, at most " + std::to_string(kMaxStabilityObjects) +
                            " are supported");
  std::sort(ids_.begin(), ids_.end());
  for (std::size_t i = 0; i < ids_.size(); ++i) {
    throwInputErrorUnless(
        ids_[i] >= 2, "support-edge model: object id " + std::to_string(ids_[i]) + " is not >= 2");
    throwInputErrorUnless(
        i == 0 || ids_[i] != ids_[i - 1],
        "support-edge model: object id " + std::to_string(ids_[i]) + " appears twice");
  }
  throwInputErrorUnless(!samples_.empty(), "support-edge model: no samples");
  const int n = static_cast<int>(ids_.size());
  indexed_.reserve(samples_.size());
  resting_on_.assign(n, 0);
  for (std::size_t s = 0; s < samples_.size(); ++s) {
    const std::string where = "support-edge model, sample " + std::to_string(s);
    IndexedSample x;
    x.supporters.assign(n, 0);
    for (const auto& [a, b] : samples_[s].edges) {
      throwInputErrorUnless(b != kTableId, where + ": an edge points into the table");
      throwInputErrorUnless(a != b, where + ": self edge on object " + std::to_string(a));
      const int ib = indexOf(b);
      throwInputErrorUnless(ib >= 0, where + ": edge names unknown object " + std::to_string(b));
      if (a == kTableId) continue;
      const int ia = indexOf(a);
      throwInputErrorUnless(ia >= 0, where + ": edge names unknown object " + std::to_string(a));
      x.supporters[ib] |= objectBit(ia);
    }
    for (int id : samples_[s].not_motionless) {
      const int i = indexOf(id);
      throwInputErrorUnless(
          i >= 0, where + ": not-motionless entry names unknown object " + std::to_string(id));
      x.not_motionless |= objectBit(i);
    }
    for (const auto& [lower, upper] : samples_[s].rests_on) {
      const int il = indexOf(lower), iu = indexOf(upper);
      throwInputErrorUnless(il >= 0 && iu >= 0 && il != iu,
                            where + ": resting pair (" + std::to_string(lower) + ", " +
                                std::to_string(upper) +
                                ") names an unknown object or is a self pair");
      resting_on_[il] |= objectBit(iu);
    }
    indexed_.push_back(std::move(x));
  }
}

std::vector<ObjectMask> SupportEdgeModel::interactions() const {
  const int n = static_cast<int>(ids_.size());
  std::vector<ObjectMask> links(n, 0);
  for (const auto& x : indexed_) {
    for (int o = 0; o < n; ++o) {
      links[o] |= x.supporters[o];
      for (ObjectMask sup = x.supporters[o]; sup; sup &= sup - 1) {
        links[__builtin_ctzll(sup)] |= objectBit(o);
      }
    }
  }
  return links;
}

std::unique_ptr<StabilityView> SupportEdgeModel::view(ObjectMask group) const {
  requirePrecondition(isClosedGroup(group),
                      "SupportEdgeModel::view: group closed under interactions()");
  const int n = static_cast<int>(ids_.size());
  std::vector<ObjectMask> flat;
  flat.reserve(indexed_.size() * n);
  std::vector<ObjectMask> base;
  base.reserve(indexed_.size());
  for (const auto& x : indexed_) {
    flat.insert(flat.end(), x.supporters.begin(), x.supporters.end());
    base.push_back(x.not_motionless);
  }
  return std::make_unique<SupportEdgeView>(group & allObjects(), flat, base, n);
}

}  // namespace cairn::reasoning

#include "cairn/reasoning/equilibrium_model.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <unordered_map>

#include "cairn/core/error.h"
#include "cairn/core/precondition.h"
#include "cairn/core/parallel_for.h"

namespace cairn::reasoning {

struct EquilibriumModel::SampleData {
  std::unique_ptr<EquilibriumCheck> check;
  std::vector<ObjectMask> neighbours;  // per index: objects it touches in this sample
};

namespace {

struct MaskPairHash {
  std::size_t operator()(const std::pair<ObjectMask, ObjectMask>& k) const {
    std::uint64_t h = k.first * 0x9E3779B97F4A7C15ull;
    h ^= (k.second + 0x632BE59BD9B4E019ull) * 0xBF58476D1CE4E5B9ull;
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

std::vector<int> idsOf(ObjectMask mask, const std::vector<int>& ids) {
  std::vector<int> out;
  for (; mask; mask &= mask - 1) out.push_back(ids[__builtin_ctzll(mask)]);
  return out;
}

class EquilibriumView final : public StabilityView {
 public:
  EquilibriumView(ObjectMask group, const std::vector<int>& ids, const std::vector<Scene>& samples,
                  const std::vector<std::shared_ptr<const EquilibriumModel::SampleData>>& data)
      : group_(group), ids_(ids) {
    // Classes: samples whose group geometry (and contact structure) is bitwise identical.
    std::map<std::vector<std::uint64_t>, int> class_of;
    for (std::size_t s = 0; s < samples.size(); ++s) {
      std::vector<std::uint64_t> key;
      auto put = [&key](double v) {
        std::uint64_t bits;
        std::memcpy(&bits, &v, sizeof bits);
        key.push_back(bits);
      };
      const Scene& scene = samples[s];
      for (int k = 0; k < 3; ++k) put(scene.gravity[k]);
      for (int k = 0; k < 3; ++k) put(scene.table.normal[k]);
      put(scene.table.offset);
      for (const SceneObject& o : scene.objects) {
        const int i =
            static_cast<int>(std::lower_bound(ids.begin(), ids.end(), o.id) - ids.begin());
        if (!(group & objectBit(i))) continue;
        key.push_back(static_cast<std::uint64_t>(o.primitive.type()));
        const Eigen::VectorXd state = o.primitive.state();
        for (Eigen::Index k = 0; k < state.size(); ++k) put(state[k]);
        key.push_back(data[s]->neighbours[i]);
      }
      auto [it, fresh] = class_of.emplace(key, static_cast<int>(representative_.size()));
      if (fresh) {
        representative_.push_back(data[s]);
        weights_.push_back(0);
      }
      ++weights_[it->second];
    }
    component_cache_.resize(representative_.size());
    words_ = (static_cast<int>(representative_.size()) + 63) / 64;
  }

  ObjectMask group() const override { return group_; }
  const std::vector<int>& classWeights() const override { return weights_; }

  const InstabilityMap& unstable(ObjectMask present, ObjectMask fixed) override {
    auto key = std::make_pair(present, fixed);
    auto it = cache_.find(key);
    if (it != cache_.end()) return it->second;
    return cache_.emplace(key, compute(present & group_, fixed & present & group_)).first->second;
  }

 private:
  // Objects of component C (movable, connected) that are not motionless in class c, with the
  // fixed neighbours `fixed_nb` and everything of the group outside `present` removed.
  ObjectMask componentUnstable(int c, ObjectMask C, ObjectMask fixed_nb, ObjectMask present) {
    auto& cache = component_cache_[c];
    auto key = std::make_pair(C, fixed_nb);
    auto it = cache.find(key);
    if (it != cache.end()) return it->second;
    EquilibriumQuery q;
    q.removed = idsOf(group_ & ~present, ids_);
    q.fixed = idsOf(fixed_nb, ids_);
    q.only = idsOf(C, ids_);
    const EquilibriumResult r = representative_[c]->check->check(q);
    ObjectMask out = 0;
    for (ObjectMask cs = C; cs; cs &= cs - 1) {
      const int o = __builtin_ctzll(cs);
      const ObjectEquilibrium* e = r.find(ids_[o]);
      if (!e || !e->evaluated || !e->motionless) out |= objectBit(o);
    }
    cache.emplace(key, out);
    return out;
  }

  InstabilityMap compute(ObjectMask present, ObjectMask fixed) {
    const ObjectMask movable = present & ~fixed;
    std::vector<ObjectMask> unstable_in_class(representative_.size(), 0);
    ObjectMask any = 0;
    for (std::size_t c = 0; c < representative_.size(); ++c) {
      const auto& nb = representative_[c]->neighbours;
      ObjectMask left = movable, result = 0;
      while (left) {
        // The connected component of the lowest remaining movable object.
        ObjectMask C = left & (~left + 1), frontier = C;
        while (frontier) {
          const int o = __builtin_ctzll(frontier);
          frontier &= frontier - 1;
          const ObjectMask fresh = nb[o] & movable & ~C;
          C |= fresh;
          frontier |= fresh;
        }
        left &= ~C;
        ObjectMask fixed_nb = 0;
        for (ObjectMask cs = C; cs; cs &= cs - 1) fixed_nb |= nb[__builtin_ctzll(cs)] & fixed;
        result |= componentUnstable(static_cast<int>(c), C, fixed_nb, present);
      }
      unstable_in_class[c] = result;
      any |= result;
    }
    InstabilityMap out;
    out.objects = any;
    out.words = words_;
    for (ObjectMask os = any; os; os &= os - 1) {
      const int o = __builtin_ctzll(os);
      std::vector<std::uint64_t> row(words_, 0);
      for (std::size_t c = 0; c < unstable_in_class.size(); ++c) {
        if (unstable_in_class[c] & objectBit(o)) row[c / 64] |= std::uint64_t{1} << (c % 64);
      }
      out.rows.insert(out.rows.end(), row.begin(), row.end());
    }
    return out;
  }

  ObjectMask group_;
  const std::vector<int>& ids_;
  std::vector<std::shared_ptr<const EquilibriumModel::SampleData>> representative_;
  std::vector<int> weights_;
  int words_ = 1;
  std::vector<std::unordered_map<std::pair<ObjectMask, ObjectMask>, ObjectMask, MaskPairHash>>
      component_cache_;
  std::unordered_map<std::pair<ObjectMask, ObjectMask>, InstabilityMap, MaskPairHash> cache_;
};

// Sorted object ids of a scene, checked against the first sample's.
std::vector<int> sceneIds(const Scene& scene) {
  std::vector<int> ids;
  for (const auto& o : scene.objects) ids.push_back(o.id);
  std::sort(ids.begin(), ids.end());
  return ids;
}

}  // namespace

EquilibriumModel::EquilibriumModel(std::vector<Scene> samples, const ContactOptions& contact,
                                   const EquilibriumOptions& equilibrium, int threads)
    : samples_(std::move(samples)) {
  throwInputErrorUnless(!samples_.empty(), "equilibrium model: no samples");
  std::string why;
  if (!contact.isValid(&why)) throw InputError("equilibrium model: contact options: " + why);
  std::vector<std::vector<Contact>> contacts(samples_.size());
  parallelFor(samples_.size(), threads,
              [&](std::size_t s) { contacts[s] = findContacts(samples_[s], contact); });
  init(std::move(contacts), equilibrium);
}

EquilibriumModel::EquilibriumModel(std::vector<Scene> samples,
                                   std::vector<std::vector<Contact>> contacts,
                                   const EquilibriumOptions& equilibrium)
    : samples_(std::move(samples)) {
  throwInputErrorUnless(!samples_.empty(), "equilibrium model: no samples");
  throwInputErrorUnless(contacts.size() == samples_.size(),
                        "equilibrium model: " + std::to_string(contacts.size()) +
                            " contact lists for " + std::to_string(samples_.size()) + " samples");
  init(std::move(contacts), equilibrium);
}

EquilibriumModel::~EquilibriumModel() = default;

void EquilibriumModel::init(std::vector<std::vector<Contact>> contacts,
                            const EquilibriumOptions& equilibrium) {
  ids_ = sceneIds(samples_[0]);
  throwInputErrorUnless(!ids_.empty(), "equilibrium model: the samples have no objects");
  throwInputErrorUnless(static_cast<int>(ids_.size()) <= kMaxStabilityObjects,
                        "equilibrium model: " + std::to_string(ids_.size()) + " objects, at most " +
                            std::to_string(kMaxStabilityObjects) + " are supported");
  for (std::size_t i = 1; i < ids_.size(); ++i) {
    throwInputErrorUnless(ids_[i] != ids_[i - 1], "equilibrium model: object id " +
                                                      std::to_string(ids_[i]) + " appears twice");
  }
  data_.reserve(samples_.size());
  resting_on_.assign(ids_.size(), 0);
  // The samples' checks share one cache of LP bases, whichever thread asks them.
  EquilibriumOptions shared = equilibrium;
  if (!shared.basis_cache) shared.basis_cache = makeLpBasisCache();
  const double cos45 = std::sqrt(0.5);
  for (std::size_t s = 0; s < samples_.size(); ++s) {
    throwInputErrorUnless(
        sceneIds(samples_[s]) == ids_,
        "equilibrium model: sample " + std::to_string(s) + " has other object ids than sample 0");
    auto d = std::make_shared<SampleData>();
    d->neighbours.assign(ids_.size(), 0);
    for (const Contact& c : contacts[s]) {
      const int a = indexOf(c.body_a), b = indexOf(c.body_b);
      if (a < 0 || b < 0) continue;  // the table, or validated by EquilibriumCheck below
      d->neighbours[a] |= objectBit(b);
      d->neighbours[b] |= objectBit(a);
      const double g = samples_[s].gravity.norm();
      if (!(g > 0.0)) continue;  // rejected by EquilibriumCheck below
      const double up = -c.normal.dot(samples_[s].gravity) / g;  // normal points from a into b
      if (up >= cos45) resting_on_[a] |= objectBit(b);
      if (up <= -cos45) resting_on_[b] |= objectBit(a);
    }
    d->check = std::make_unique<EquilibriumCheck>(samples_[s], std::move(contacts[s]), shared);
    data_.push_back(std::move(d));
  }
}

EquilibriumModel equilibriumModelOf(const SupportGraph& graph,
                                    const EquilibriumOptions& equilibrium, int threads) {
  throwInputErrorUnless(!graph.objects.empty(), "support graph: the scene has no (fitted) objects");
  std::vector<Scene> samples;
  if (!graph.probabilistic) {
    samples.push_back(graph.scene.bestScene());
  } else {
    const bool known = static_cast<int>(graph.sample_edges.size()) == graph.samples;
    // Failed samples have weight 0 (a lone unsupported object's samples have no edges but are
    // not failed).
    const std::vector<double> weights = known ? graph.sampleWeights() : std::vector<double>();
    for (int i = 0; i < graph.samples; ++i) {
      if (known && (static_cast<std::size_t>(i) >= weights.size() || weights[i] == 0.0)) continue;
      samples.push_back(graph.sampleScene(i));
    }
  }
  throwInputErrorUnless(!samples.empty(), "support graph: every sample failed");
  return EquilibriumModel(std::move(samples), ContactOptions{}, equilibrium, threads);
}

std::vector<ObjectMask> EquilibriumModel::interactions() const {
  std::vector<ObjectMask> links(ids_.size(), 0);
  for (const auto& d : data_) {
    for (std::size_t i = 0; i < ids_.size(); ++i) links[i] |= d->neighbours[i];
  }
  return links;
}

std::unique_ptr<StabilityView> EquilibriumModel::view(ObjectMask group) const {
  requirePrecondition(isClosedGroup(group),
                      "EquilibriumModel::view: group closed under interactions()");
  return std::make_unique<EquilibriumView>(group & allObjects(), ids_, samples_, data_);
}

}  // namespace cairn::reasoning

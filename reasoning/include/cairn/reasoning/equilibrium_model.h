#pragma once
/// @file
/// The exact stability model of the removal planner: the static-equilibrium analysis
/// (cairn/reasoning/equilibrium_check.h) re-run on each sampled scene restricted to the objects
/// still on the table, with the braced objects fixed like the table.
///
/// Object o ∈ P \ F is not motionless in sample s iff the equilibrium LP of sample s, with the
/// objects outside P removed (and all their contacts) and the objects of F fixed, leaves o with
/// a residual above the tolerance (or cannot be solved for o's component). Contacts are found
/// once per sample in the full scene; removing objects only removes their contacts.
///
/// Cost and caching. The LP splits into connected components of the movable objects; each
/// component's answer depends only on its objects and on which of its neighbours are fixed, so
/// results are cached per (sample, component, fixed neighbours) and shared between queries.
/// Samples whose group geometry is bitwise identical share one class. Still one LP per sample
/// and component: use it to verify plans (verifyRemovalPlan) and for small scenes; the
/// SupportEdgeModel plans large scenes fast.

#include <memory>
#include <string>
#include <vector>

#include "cairn/core/scene.h"
#include "cairn/reasoning/contact.h"
#include "cairn/reasoning/contact_detector.h"
#include "cairn/reasoning/equilibrium_check.h"
#include "cairn/reasoning/stability_model.h"
#include "cairn/reasoning/support_graph.h"

namespace cairn::reasoning {

/// StabilityModel over the sampled scenes' static equilibrium (see the file comment).
class EquilibriumModel final : public StabilityModel {
 public:
  /// Finds the contacts of every sample (in parallel on `threads` threads, 0: all cores; the
  /// result does not depend on it).
  /// @param samples the m sampled scenes; every sample has the same object ids (>= 2, at most
  ///        kMaxStabilityObjects)
  /// @throws InputError when there are no samples or no objects, the samples' object ids differ,
  ///         there are more than kMaxStabilityObjects objects, the options are invalid or a
  ///         sample is unusable (findContacts, EquilibriumCheck).
  EquilibriumModel(std::vector<Scene> samples, const ContactOptions& contact = {},
                   const EquilibriumOptions& equilibrium = {}, int threads = 0);
  /// As above with each sample's contacts already known (e.g. from the support analysis):
  /// `contacts[s]` are sample s's contacts (findContacts order).
  /// @throws InputError as above, or when contacts and samples differ in number.
  EquilibriumModel(std::vector<Scene> samples, std::vector<std::vector<Contact>> contacts,
                   const EquilibriumOptions& equilibrium = {});
  ~EquilibriumModel() override;

  std::string name() const override { return "equilibrium"; }
  const std::vector<int>& objectIds() const override { return ids_; }
  int sampleCount() const override { return static_cast<int>(samples_.size()); }
  std::vector<ObjectMask> interactions() const override;
  std::vector<ObjectMask> restingOn() const override { return resting_on_; }
  std::unique_ptr<StabilityView> view(ObjectMask group) const override;

  /// The sampled scenes.
  const std::vector<Scene>& samples() const { return samples_; }

  /// Per-sample data shared with the views (defined in the .cpp).
  struct SampleData;

 private:
  void init(std::vector<std::vector<Contact>> contacts, const EquilibriumOptions& equilibrium);

  std::vector<int> ids_;
  std::vector<Scene> samples_;
  std::vector<std::shared_ptr<const SampleData>> data_;
  std::vector<ObjectMask> resting_on_;
};

/// The equilibrium model of a support graph's samples: sample i regenerated with
/// SupportGraph::sampleScene (a deterministic graph: its scene's best scene), leaving out the
/// samples whose edge list is empty (failed) when per-sample edges are known. Contacts with
/// the default ContactOptions.
/// @throws InputError when the graph has no objects or the samples are unusable.
EquilibriumModel equilibriumModelOf(const SupportGraph& graph,
                                    const EquilibriumOptions& equilibrium = {}, int threads = 0);

}  // namespace cairn::reasoning

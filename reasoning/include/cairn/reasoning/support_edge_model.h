#pragma once
/// @file
/// The fast stability model of the removal planner: the per-sample support edges of the
/// probabilistic support graph, propagated along support chains.
///
/// Model. In sample s, with the objects P on the table and the objects F ⊆ P held still, object
/// o ∈ P \ F is not motionless iff
///   - o is not motionless in the full sampled scene s, or
///   - some object a with the edge SUPP_s(a, o) has been taken away (a ∉ P), or
///   - some object a ∈ P \ F with the edge SUPP_s(a, o) is not motionless (it falls with its
///     supporter);
/// the least set closed under these rules (a cycle of mutual supports without a falling source
/// stays put). Held objects and the table never move; they stop the propagation. The table's
/// edges are ignored (the table is never taken away).
///
/// Exactness. The edges SUPP_s(a, o) say what happens when a alone is taken out of the full
/// scene s. The model is exact for single removals and for sequences in which no support becomes
/// necessary only after another has gone (redundant supports, e.g. a board on three legs any two
/// of which hold it); for those use EquilibriumModel, or verify a plan with it
/// (verifyRemovalPlan in cairn/reasoning/removal_planner.h).
///
/// Speed. Samples with identical support structure within a group are one class; queries are
/// bit-parallel over classes and cached.

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cairn/reasoning/stability_model.h"
#include "cairn/reasoning/support_analysis.h"
#include "cairn/reasoning/support_graph.h"

namespace cairn::reasoning {

/// The support structure of one sampled scene.
struct SampleSupport {
  /// Direct support edges (supporter id, supported id) of the sample; the supporter may be the
  /// table (kTableId), whose edges are ignored.
  std::vector<std::pair<int, int>> edges;
  /// Ids of objects that are not motionless in the full sampled scene.
  std::vector<int> not_motionless;
  /// Pairs (lower id, upper id): the upper object rests on the lower one (a bottom-up contact);
  /// used only to avoid braces that would carry an object (RemovalPlannerOptions).
  std::vector<std::pair<int, int>> rests_on;
};

/// The support structure of one analysed sample: its edges; as not motionless the objects whose
/// full-scene equilibrium is known and fails, and the floating ones; as resting pairs the
/// object-object bottom-up edges (steq-sp, SupportEdge::Kind::kBottomUp).
SampleSupport sampleSupportOf(const SupportRelation& relation);

/// StabilityModel over per-sample support edges (see the file comment).
class SupportEdgeModel final : public StabilityModel {
 public:
  /// @param object_ids the scene's object ids (>= 2, distinct, at most kMaxStabilityObjects)
  /// @param samples one entry per sampled scene (at least one)
  /// @throws InputError when an id repeats or is < 2, there are no objects or more than
  ///         kMaxStabilityObjects, there are no samples, or an edge or a not-motionless entry
  ///         names an unknown object, points into the table or is a self edge.
  SupportEdgeModel(std::vector<int> object_ids, std::vector<SampleSupport> samples);

  std::string name() const override { return "support-edges"; }
  const std::vector<int>& objectIds() const override { return ids_; }
  int sampleCount() const override { return static_cast<int>(samples_.size()); }
  std::vector<ObjectMask> interactions() const override;
  std::vector<ObjectMask> restingOn() const override { return resting_on_; }
  std::unique_ptr<StabilityView> view(ObjectMask group) const override;

  /// The samples as given (ids), for inspection.
  const std::vector<SampleSupport>& samples() const { return samples_; }

 private:
  // Per sample in index form: supporters of each object (mask per object), and base unstable.
  struct IndexedSample {
    std::vector<ObjectMask> supporters;  // supporters[o]: objects a with SUPP(a, o)
    ObjectMask not_motionless = 0;
  };
  std::vector<int> ids_;
  std::vector<SampleSupport> samples_;
  std::vector<IndexedSample> indexed_;
  std::vector<ObjectMask> resting_on_;
};

/// The support-edge model of a support graph's samples (SupportGraph::sample_edges).
///
/// What the graph does not keep is inferred (request to the support-graph code: keep per
/// sample whether it failed, its not-motionless objects and its bottom-up pairs):
///  - a sample with an empty edge list while the graph has objects failed and is left out;
///  - an object with no incoming edge in a sample (not even from the table) is not motionless
///    there (SUPP(A, B) requires B motionless);
///  - the resting pairs (for braces that would carry) are the bottom-up contacts (within 45
///    degrees of the upward direction) of the graph scene's mean scene (one contact detection).
/// @throws InputError when the graph has no objects, no per-sample edges (a graph read from
///         JSON written without samples), per-sample edges for fewer or more samples than it
///         says, only failed samples, or edges naming unknown objects.
SupportEdgeModel supportEdgeModelOf(const SupportGraph& graph);

}  // namespace cairn::reasoning

#pragma once
/// @file
/// The observation every probabilistic answer is conditioned on: the camera saw the scene at
/// rest. One definition of "a sampled scene that contradicts the observation", used by the
/// standing-scene support graph (support_graph.h: its samples are the sampled scenes that stand,
/// so the removal plan's risks, the planner and the checker, which take their samples from the
/// graph, use it too).
///
/// A movable object is at rest in a concrete scene when its own part holds
/// (ObjectSupport::at_rest):
///  - it touches something (an object that touches nothing falls), and
///  - steq-sp: its centre of mass lies inside its bottom-up support polygon (by the polygon
///    margin), or its static-equilibrium LP finds it motionless (locally, with the analysis's
///    `neighborhood`);
///  - steq: its static-equilibrium LP over the whole scene finds it motionless;
/// and, whatever the method, it does not interpenetrate another object deeper than
/// interpenetrationTolerance = 2 delta (ContactOptions::delta): the camera saw solid bodies,
/// which do not overlap. The tolerance follows from the contact threshold: delta is the scale
/// of one primitive's fitting error on Kinect data (contact_detector.h), so two fitted surfaces
/// that touch in the world may each lie up to delta inside the other, an overlap of up to
/// 2 delta; deeper, the two bodies cannot both be where the sample puts them (a board's hidden
/// underside drawn through the short block it lies on). Both objects of such a pair are not at
/// rest (the standing graph redraws both, support_graph.h). The table is not part of this test:
/// every hidden extent is bounded by the table already (the sampler), and the fitter rejects
/// fits below it.
/// Fixed (braced) objects are at rest (a movable object in one is not). A sampled scene stands
/// when every movable object is at rest; a scene in which some object is not contradicts the
/// observation.

#include <utility>
#include <vector>

#include "cairn/reasoning/contact.h"
#include "cairn/reasoning/contact_detector.h"
#include "cairn/reasoning/support_analysis.h"

namespace cairn::reasoning {

/// The deepest interpenetration of two objects that touch within their fitting errors:
/// 2 options.delta, m (see the file comment).
double interpenetrationTolerance(const ContactOptions& options);

/// Whether contact `c` is two objects (not the table) interpenetrating deeper than the
/// tolerance: c.distance < -interpenetrationTolerance(options) (ObjectSupport::interpenetrated).
bool interpenetrates(const Contact& c, const ContactOptions& options);

/// Ids of the movable objects whose own part of the condition fails (ObjectSupport::at_rest
/// false: they touch nothing or are not in equilibrium) or that interpenetrate a fixed object,
/// ascending.
/// @throws InputError when some object's state is unknown (an analysis without check_rest).
std::vector<int> unbalancedObjects(const SupportRelation& relation);

/// The pairs (a, b), a < b, of movable objects that interpenetrate deeper than the tolerance
/// (ObjectSupport::interpenetrated), ascending.
std::vector<std::pair<int, int>> interpenetratingPairs(const SupportRelation& relation);

/// Ids of the objects not at rest (ascending): the `unbalanced` ones not in `left_out`
/// (ascending; objects whose rest the condition leaves out, support_graph.h) and both objects
/// of each of `pairs`, left out or not (an object excused from its rest is solid all the same).
std::vector<int> objectsNotAtRest(const std::vector<int>& unbalanced,
                                  const std::vector<std::pair<int, int>>& pairs,
                                  const std::vector<int>& left_out);

/// objectsNotAtRest of the analysed scene (empty when the scene stands, see the file comment).
/// @throws InputError as unbalancedObjects.
std::vector<int> objectsNotAtRest(const SupportRelation& relation,
                                  const std::vector<int>& left_out = {});

/// Whether the analysed scene stands (every object at rest, see the file comment).
/// @throws InputError as unbalancedObjects.
bool sceneStands(const SupportRelation& relation);

}  // namespace cairn::reasoning

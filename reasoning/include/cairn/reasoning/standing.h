#pragma once
/// @file
/// The observation every probabilistic answer is conditioned on: the camera saw the scene at
/// rest. One definition of "a sampled scene that contradicts the observation", used by the
/// standing-scene support graph (support_graph.h: its samples are the sampled scenes that stand,
/// so the removal plan's risks, the planner and the checker, which take their samples from the
/// graph, use it too).
///
/// A movable object is at rest in a concrete scene (ObjectSupport::at_rest) when
///  - it touches something (an object that touches nothing falls), and
///  - steq-sp: its centre of mass lies inside its bottom-up support polygon (by the polygon
///    margin), or its static-equilibrium LP finds it motionless (locally, with the analysis's
///    `neighborhood`);
///  - steq: its static-equilibrium LP over the whole scene finds it motionless.
/// Fixed (braced) objects are at rest. A sampled scene stands when every movable object is at
/// rest; a scene in which some object is not contradicts the observation.

#include <vector>

#include "cairn/reasoning/support_analysis.h"

namespace cairn::reasoning {

/// Whether the analysed scene stands (every object at rest, see the file comment).
/// @throws InputError when some object's state is unknown (an analysis without check_rest).
bool sceneStands(const SupportRelation& relation);

/// Ids of the objects not at rest (empty when the scene stands), in scene order.
/// @throws InputError as sceneStands.
std::vector<int> objectsNotAtRest(const SupportRelation& relation);

}  // namespace cairn::reasoning

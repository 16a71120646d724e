#pragma once
/// @file
/// ProbabilisticScene <-> the scene fields of cairn_msgs/SupportGraph (table, gravity, objects
/// with P(type) and per-type Gaussians of declared dimension). The support edges are converted
/// in graph_conversion.h.

#include "cairn/dds/message_limits.h"
#include "cairn/perception/probabilistic_scene.h"
#include "cairn_msgs/msg/SupportGraph.h"

namespace cairn::dds {

/// Sets msg->table(), gravity() and objects() from `scene` (frame C, m, m/s^2). Each object's
/// label is its most likely type ("box", "cylinder", "sphere"), or "unfit".
/// The message's existing storage is reused (no allocation once its capacity fits).
void setSceneFields(const perception::ProbabilisticScene& scene,
                    cairn_msgs::msg::SupportGraph* msg);

/// The probabilistic scene of a received graph message (source left empty: it is in the
/// header).
/// @throws InputError naming the object and field when the sample is unusable: more than
///         limits.max_objects objects or max_hull_points hull points, an object id < 2 or
///         repeated, objects not sorted by id, a non-finite or non-unit table normal, non-finite
///         offset / hull / gravity, zero gravity, a Gaussian of unknown type, repeated type,
///         declared dimension != the type's state dimension, mean or covariance of another size
///         than declared (inconsistent dimensions), a NaN anywhere, P(type) not a distribution,
///         a type with P > 0 but no Gaussian, a covariance that is not symmetric PSD, an unfit
///         object with Gaussians, or a `best` primitive that is not usable.
perception::ProbabilisticScene sceneFromMsg(const cairn_msgs::msg::SupportGraph& msg,
                                            const MessageLimits& limits);
/// The same written into `*scene`, reusing its storage (objects, hull, Gaussian scratch); every
/// field is overwritten (`source` emptied). On InputError *scene is valid but unspecified.
void sceneFromMsg(const cairn_msgs::msg::SupportGraph& msg, const MessageLimits& limits,
                  perception::ProbabilisticScene* scene);

}  // namespace cairn::dds

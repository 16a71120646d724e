#pragma once
/// @file
/// One hypothesis of the modified RANSAC (primitive_fitter.h): a concrete primitive fitted to a
/// minimal sample of an object's points, with its score on the object's points and the extents
/// the points leave open.
///
/// Frame: the camera frame C (x right, y down, z forward), metres.

#include <Eigen/Core>
#include <vector>

#include "cairn/core/primitive.h"

namespace cairn::perception {

/// A face of a hypothesis whose position the points do not determine: the face may move
/// outwards along `direction_C` by any amount in [0, max_extension] without entering space the
/// camera saw to be empty and without going below the table. For a box the face is the one
/// whose outward normal is `direction_C` (the box grows along that axis and its centre moves by
/// half the amount); for a cylinder it is the cap on that side of the axis.
///
/// Contact: when the face points up or down (within 60 degrees of the table normal) and the
/// range ends at a surface — the table plane or another object's observed volume — no more than
/// the snap distance away, the face is taken to rest on / hold up that surface: hidden, because
/// the surface it touches hides it. It then reaches the surface (`contact` true: the extent is
/// exactly max_extension), as table contact does for the bottom of an object on the table.
///
/// Surface: the same kind of range (a face pointing up or down, ending at the table or another
/// object's volume) longer than the snap distance. Whether such a face reaches the surface the
/// points cannot tell; the distribution keeps both alternatives (PrimitiveDistribution's reach
/// Gaussians) and the condition that the scene stands decides between them (support_graph.h).
struct HiddenExtent {
  Eigen::Vector3d direction_C = Eigen::Vector3d::UnitZ();  ///< unit outward face normal, frame C
  double max_extension = 0.0;                              ///< m, >= 0
  bool contact = false;  ///< the face reaches a surface at max_extension (see above)
  bool surface = false;  ///< the range ends at a surface farther than the snap distance
};

/// A fitted hypothesis. `primitive` spans the object's points (with a robust trim of the
/// extremes) and, for objects resting on the table, reaches down to the table plane; the faces
/// listed in `hidden` may extend further (see HiddenExtent).
struct Hypothesis {
  Primitive primitive;  ///< the fitted primitive; its type is the hypothesis's type
  int inliers = 0;      ///< scoring points within the inlier threshold of the surface
  double sse = 0.0;     ///< truncated SSE ε: sum over the scoring points of min(d², τ²), m²
  std::vector<HiddenExtent> hidden;  ///< open extents (filled for hypotheses that get weight)

  /// The hypothesis's type.
  PrimitiveType type() const { return primitive.type(); }
};

}  // namespace cairn::perception

#pragma once
// Averaging primitive states despite their symmetries.
//
// The same solid has several state vectors: a quaternion q and -q are the same rotation; a box
// is unchanged by the 24 rotations that permute its axes (with signs), its edge lengths permuted
// along; a cylinder's axis has no sign. Before averaging, every hypothesis is re-expressed in the
// representation closest to a reference (the smallest rotation angle between the box frames, the
// axis on the reference's side, the quaternion in the reference's hemisphere). The reference is
// the highest-weight hypothesis in canonical form (box: the local z axis the one closest to up,
// then x the one closest to the camera's x; cylinder: the axis pointing up, or to +x when
// horizontal), then the weighted mean itself (a second pass).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "cairn/core/primitive.h"
#include "cairn/perception/hypothesis.h"
#include "cairn/perception/primitive_distribution.h"

namespace cairn::perception::detail {

/// The 24 rotation matrices that map the coordinate axes onto themselves (signed permutation
/// matrices with determinant +1).
const std::array<Eigen::Matrix3d, 24>& axisPermutations();

/// `box` re-expressed with the frame closest (smallest rotation angle) to `R_ref`, edge lengths
/// permuted with the axes, the quaternion in the hemisphere of `R_ref` (q·q_ref >= 0).
Box alignBox(const Box& box, const Eigen::Quaterniond& R_ref);
/// `cylinder` with its axis flipped if it points away from `axis_ref`.
Cylinder alignCylinder(const Cylinder& cylinder, const Eigen::Vector3d& axis_ref);
/// `p` aligned to `reference` (same type; spheres are returned unchanged).
Primitive alignTo(const Primitive& p, const Primitive& reference);
/// The canonical representation of `p` (see the file comment); `up` is unit.
Primitive canonical(const Primitive& p, const Eigen::Vector3d& up);

/// Per-component variance floors added to every covariance (regularization): centre (1 mm)²,
/// quaternion components 0.005² (about 0.6 degrees), axis components 0.01² (about 0.6 degrees),
/// sizes (1 mm)².
Eigen::VectorXd varianceFloor(PrimitiveType type);

/// The Gaussian of weighted hypotheses of one type: weighted mean and covariance of the aligned
/// state vectors, each hypothesis spread uniformly over its hidden extents (mixture moments, in
/// closed form). The mean's quaternion / axis is normalized; the covariance is symmetrized, its
/// negative eigenvalues (round-off) clipped and varianceFloor(type) added.
/// `weights` are non-negative, not all zero (normalized here); `hypotheses` all have `type`.
/// `reach_surfaces`: the hidden faces whose range ends at a surface beyond the snap distance
/// (HiddenExtent::surface) reach it, like contact faces (the reach alternative); otherwise they
/// spread uniformly like the other hidden faces.
/// @throws std::logic_error when the inputs are empty, of different sizes or of other types.
TypeGaussian weightedGaussian(PrimitiveType type, const std::vector<Hypothesis>& hypotheses,
                              const std::vector<double>& weights, const Eigen::Vector3d& up,
                              bool reach_surfaces = false);

}  // namespace cairn::perception::detail

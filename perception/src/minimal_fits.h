#pragma once
// Minimal-sample fits of the modified RANSAC: each primitive type from three points with normals,
// completed from the object's points where the sample does not determine a parameter (box
// extents, cylinder height). Frame C, metres.

#include <Eigen/Core>
#include <array>
#include <optional>
#include <vector>

#include "cairn/core/primitive.h"

namespace cairn::perception::detail {

/// A sample point with its unit normal (towards the camera, i.e. outwards).
struct OrientedPoint {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
};

/// The minimal sample shared by all types.
using MinimalSample = std::array<OrientedPoint, 3>;

/// What the fits need besides the sample.
struct FitContext {
  const std::vector<Eigen::Vector3d>* points = nullptr;  ///< the points the fits complete from
  /// The same points by coordinate (arrays of points->size()), for vectorized loops; null: the
  /// fits copy them from `points` when needed.
  const double* x = nullptr;
  const double* y = nullptr;
  const double* z = nullptr;
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();  ///< unit, against gravity
  /// Unit horizontal (⊥ up) principal direction of the points: the in-plane orientation of a box
  /// seen only from its top face.
  Eigen::Vector3d major_horizontal = Eigen::Vector3d::UnitX();
  double inlier_threshold = 0.008;  ///< τ, m: which points belong to a face when placing it
  double trim = 0.005;              ///< fraction of extreme points ignored per side for extents
  double min_radius = 0.005;        ///< m
  double max_radius = 0.5;          ///< m
  double min_size = 0.003;          ///< m, smallest edge / height
};

/// Why a minimal sample is degenerate.
enum class Degeneracy {
  kNone,             ///< usable
  kTooClose,         ///< two points closer than the minimum separation
  kCollinear,        ///< the three points (nearly) on a line
  kParallelNormals,  ///< all normals within about 10 degrees: one face, only a box can use it
};
/// A short description ("points too close", ...).
const char* toString(Degeneracy d);

/// The degeneracy of a sample: points closer than `min_separation` (m), collinear points, or all
/// normals within about 10 degrees of each other.
Degeneracy sampleDegeneracy(const MinimalSample& sample, double min_separation);

/// Box: orientation from two sample normals about 90 degrees apart (the pair closest to
/// perpendicular); when all normals are nearly parallel (one face), the second axis is `up`
/// (a box standing on the table) or, for a horizontal face, the points' major horizontal
/// direction. Extents: the trimmed range of the points along each axis; faces towards the camera
/// with points on them are then placed at the median of those points (unbiased by noise).
/// nullopt if the orientation is undetermined.
std::optional<Box> fitBox(const MinimalSample& sample, const FitContext& context);

/// Cylinders: candidate axes from the sample's normals (perpendicular to all three normals: three
/// side points; along one normal: a cap point with a side point; the cross product of two normals:
/// two side points), ordered by how well all three normals fit each axis (⊥ on the side, ∥ on a
/// cap). For each of the best kMaxCylinderCandidates distinct axes the circle is fitted to the
/// object's points (every ⌊n / 256⌋-th: 256 to 511 of them when there are more; algebraic fit in
/// the plane ⊥ axis, points at a cap towards the camera left out, then Gauss-Newton on the points
/// near the circle; the points near the circle must spread over an arc of at least kMinCylinderArc:
/// their mean direction must be no longer than that of directions spread evenly over such an arc)
/// and the height is the points' axial range within the radius (trimmed; a cap towards the camera
/// with points on it at their median). Candidates that do not explain every sample point (on the
/// side at the radius, or on a cap) are dropped; the caller scores the rest. Empty when none is
/// valid.
std::vector<Cylinder> fitCylinders(const MinimalSample& sample, const FitContext& context);

/// Smallest arc (rad) the points near a cylinder's side must cover: a flat face is not taken for
/// a slice of a huge cylinder. 45 degrees.
inline constexpr double kMinCylinderArc = 0.7853981633974483;

/// Most cylinder candidates fitCylinders returns.
inline constexpr std::size_t kMaxCylinderCandidates = 2;

/// Sphere: centre and radius from c = p_i - r n_i in the least-squares sense, refined
/// (Gauss-Newton) on the points near that sphere (every ⌊n / 256⌋-th point, as for the circle).
/// nullopt when the normals are nearly parallel, the sample points disagree or the radius is out
/// of range.
std::optional<Sphere> fitSphere(const MinimalSample& sample, const FitContext& context);

}  // namespace cairn::perception::detail

#pragma once
/// @file
/// Straight motions between poses and paths of poses, as the planner and the schedule use them.
///
/// A path is a list of waypoints (TCP poses X_CH, frame C); consecutive waypoints are joined by
/// the straight motion of interpolatePose: the position moves linearly, the orientation turns
/// about a fixed axis (spherical linear interpolation along the shorter arc). This is the
/// interpolation OMPL's SE(3) state space uses, so every path of a schedule can be re-checked by
/// anyone who densifies it this way.

#include <Eigen/Geometry>
#include <vector>

namespace cairn::planner {

/// The pose at fraction t in [0, 1] of the straight motion from a to b (see the file comment).
Eigen::Isometry3d interpolatePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double t);

/// Rotation angle between the orientations of a and b, rad, in [0, pi].
double rotationAngle(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);

/// Upper bound of how far any point within `radius` m of the moving frame's origin travels on
/// the straight motion from a to b: |Δp| + radius · angle, m.
double poseDisplacement(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double radius);

/// The sum of poseDisplacement over consecutive waypoints, m (0 for fewer than two).
double pathLength(const std::vector<Eigen::Isometry3d>& waypoints, double radius);

/// The waypoints with poses inserted on each straight motion so that consecutive poses are at
/// most `max_step` m apart in poseDisplacement(·, ·, radius). The original waypoints are kept.
/// @pre max_step > 0, radius >= 0 (checked: std::logic_error).
std::vector<Eigen::Isometry3d> densifyPath(const std::vector<Eigen::Isometry3d>& waypoints,
                                           double radius, double max_step);

}  // namespace cairn::planner

#pragma once
/// @file
/// How far a primitive reaches along a direction: its half-width, and its lowest point above a
/// table. Frame: the primitive's and the table's (the same), metres. Nothing here throws.

#include <Eigen/Core>

#include "cairn/core/primitive.h"
#include "cairn/core/table.h"

namespace cairn {

/// Half the width of `p` along `direction` (normalized here; not zero), m: every point x of
/// `p` has |direction · (x - p.center())| <= this, with equality at its extreme points.
double halfWidthAlong(const Primitive& p, const Eigen::Vector3d& direction);

/// Height of the lowest point of `p` above the plane of `table` (negative: below it), m.
double lowestHeightAbove(const Primitive& p, const Table& table);

}  // namespace cairn

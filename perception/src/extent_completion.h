#pragma once
// Extents the points do not determine: table contact and hidden extents bounded by free space.
//
// Free space: a 3-D point X lies in space the camera saw to be empty when the depth observed
// through X's pixel is larger than X's depth by more than margin + 3σ(z) (σ: Kinect axial
// noise). A primitive may not occupy such space. Moving a face outwards by δ adds a slab; the
// slab violates free space when at least a quarter (and at least two) of the test points on its
// camera-facing surfaces with known depth are in free space (the points continuing an adjacent
// face, and those on a cylinder's side, lie `margin` inside it, so that a face fitted within the
// margin of the true one, seen at a grazing angle, does not see past the object). Where a test
// point continues a face that has points on it (an observed face of a box, the side of a
// cylinder when points lie on it away from its caps' rims), missing data counts as free: that
// face would have been measured there like its neighbouring pixels.
//
// Observed faces: a point belongs to the face nearest to it; only camera-facing faces can hold
// points; a face with at least max(4, 1.5 %) of the points within the inlier threshold (and not
// within it of another camera-facing face's plane too: a point along an edge is evidence of
// neither face) is observed and never extended.
// Frame C, metres; the table plane bounds everything from below.

#include <vector>

#include "cairn/core/primitive.h"
#include "cairn/core/table.h"
#include "cairn/perception/depth_image.h"
#include "cairn/perception/hypothesis.h"

namespace cairn::perception::detail {

/// Options of the extent completion (snap_distance also bounds the contact of hidden faces, see
/// HiddenExtent) (see FitterOptions for the meaning and defaults).
struct ExtentOptions {
  double snap_distance = 0.03;
  double max_extension = 0.15;
  double step = 0.005;
  double margin = 0.005;
  double inlier_threshold = 0.008;
  double min_size = 0.003;
};

/// Table contact. For a box whose lowest face points down (within 60 degrees of the table's
/// downward normal) and an upright or tilted cylinder (axis within 60 degrees of the normal):
/// when the lowest point is below the table, the bottom face / cap is moved up to the table
/// plane; when it is at most `snap_distance` above the table and the slab in between does not
/// violate free space (missing data counting as unknown), the bottom is moved down to the plane.
/// Other primitives are returned unchanged.
Primitive touchTable(const Primitive& primitive, const Table& table, const DepthImage& depth,
                     const ExtentOptions& options);

/// The faces of a box (6) or the caps of a cylinder (2) that are not observed and can move
/// outwards: how far each can go before violating free space, going below the table (by more than
/// `margin` for a face moving nearly parallel to it: the lean of a hypothesis resting on the table
/// is noise), entering one of `obstacles` or exceeding `max_extension` (not for a face pointing
/// down: the table bounds it) (searched in steps of `step`). Spheres have none. `obstacles` are the observed volumes of the other objects of the scene (solid bodies do
/// not interpenetrate): a slab enters one when at least two of its interior test points lie
/// deeper than 1 mm inside it. Hidden space behind another object stays open; only the
/// other object's own volume is closed.
std::vector<HiddenExtent> hiddenExtents(const Primitive& primitive,
                                        const std::vector<Eigen::Vector3d>& points,
                                        const Table& table, const DepthImage& depth,
                                        const ExtentOptions& options,
                                        const std::vector<Primitive>& obstacles = {});

/// The primitive with the face / cap whose outward normal is `direction_C` moved outwards by
/// `amount` (m; negative moves it inwards). Spheres and unknown directions are returned
/// unchanged.
Primitive extendFace(const Primitive& primitive, const Eigen::Vector3d& direction_C, double amount);

}  // namespace cairn::perception::detail

#pragma once
/// @file
/// The paper's modified RANSAC (section 2.2): every object becomes a distribution over
/// box / cylinder / sphere primitives instead of a single best fit.
///
/// For each object, `iterations` (k) times: draw a minimal sample of three points with normals
/// (normals estimated from the object's cloud), fit every primitive type to it (box: orientation
/// from the sample's normals, extents from the points; cylinder: axis, centre line and radius from
/// the normals, height from the points; sphere: centre and radius from the normals), and score
/// each fit on a subsample of the object's points: inliers within τ and the truncated sum of
/// squared surface distances ε = Σ min(d², τ²); a fit reaching more than τ below the table
/// (after table contact) is left out (no object passes through the table). A box fitted to one
/// face takes the upright normal nearest to the sample's unless the points show the tilt
/// beyond τ / 2. The parameters the sample does not determine
/// (extents, circle, height) come from a fixed random subsample of those points (at most
/// `completion_points`): the completion's cost does not grow with the scoring points. The
/// iteration's type is the one with the lowest ε. P(type) = (iterations won by the type) /
/// (iterations that produced a fit).
///
/// Per type, every hypothesis of that type gets the Boltzmann weight
///     w_j = exp(-(ε_j - ε_min) / β) / η,   β = beta · max(ε_min, n · (0.5 mm)²),
/// with n the number of scoring points: `beta` is a relative temperature (a hypothesis whose
/// error is larger than the best one's by the fraction `beta` gets weight 1/e). Hypotheses whose
/// weight is below 1e-4 of the best are dropped. The weighted mean and covariance of the aligned
/// state vectors (see docs/probabilistic-scene.md: q ≡ -q, box axis permutations and sign flips,
/// cylinder axis sign) give the type's Gaussian.
///
/// Partial views: extents the points do not determine are bounded by free space (a primitive may
/// not occupy space through which the camera saw a farther surface), by the table (nothing below
/// its plane) and by `max_hidden_extension` (except a face pointing down, which the table
/// bounds: a tall box seen from above may reach the table it stands on); each weighted
/// hypothesis spreads uniformly over that range, which the mixture moments account for exactly. A box seen from one side thus has a
/// larger variance in its hidden extent than in its visible ones. Table contact: when a
/// hypothesis's lowest part is within `table_snap_distance` above the table (or below it) and the
/// space in between is not seen to be empty, its bottom face / cap is moved to the table plane.
/// Likewise a hidden face pointing up or down whose range ends at the table or at another
/// object's observed volume within `table_snap_distance` reaches that surface (resting contact;
/// see HiddenExtent): the post under a plank touches the plank, the can on a board stands on it.
///
/// Frame: the camera frame C (x right, y down, z forward), metres, seconds.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "cairn/core/random.h"
#include "cairn/core/table.h"
#include "cairn/perception/depth_image.h"
#include "cairn/perception/hypothesis.h"
#include "cairn/perception/point_cloud_scene.h"
#include "cairn/perception/probabilistic_scene.h"

namespace cairn::perception {

/// Options of the modified RANSAC. Defaults suit Kinect-class clouds of table-top objects 0.5 to
/// 1.5 m from the camera.
struct FitterOptions {
  int iterations = 300;             ///< k: RANSAC iterations per object (>= 1)
  double beta = 0.05;               ///< relative Boltzmann temperature (> 0), see the file comment
  double inlier_threshold = 0.008;  ///< τ: inlier distance and SSE truncation, m (> 0)
  int scoring_points = 500;         ///< points each hypothesis is scored on (0: all points)
  /// Points a hypothesis is completed from (box extents, cylinder circle and height, sphere
  /// refinement, hidden extents): a fixed random subsample of the scoring points (0: all of
  /// them). With the defaults both are the same 500 points.
  int completion_points = 500;
  int sample_pool = 1000;           ///< points with normals that minimal samples are drawn from
  double normal_radius = 0.015;     ///< neighbourhood radius of the normal estimation, m (> 0)
  int normal_neighbors = 0;         ///< > 0: k nearest neighbours instead of the radius
  int min_points = 30;              ///< objects with fewer finite points are unfit (>= 3)
  int max_redraws = 20;             ///< redraws of a degenerate sample per iteration (>= 0)
  double min_radius = 0.005;        ///< smallest cylinder / sphere radius accepted, m
  double max_radius = 0.5;          ///< largest cylinder / sphere radius accepted, m
  double min_size = 0.003;          ///< smallest box edge / cylinder height kept, m
  double table_snap_distance = 0.03;   ///< gap to the table closed by table contact, m (>= 0)
  double max_hidden_extension = 0.15;  ///< cap on a hidden extent (not downwards), m (>= 0)
  double extension_step = 0.005;       ///< step of the free-space search, m (> 0)
  double free_space_margin = 0.005;    ///< free if seen beyond depth + margin + 3σ(z), m (>= 0)
  std::uint64_t seed = 1;              ///< object o uses splitSeed(seed, o's id)
  int threads = 0;                     ///< fitScene worker threads (0: all cores)

  /// True when usable; otherwise false with the reason in `*why` (if not null).
  bool isValid(std::string* why) const;
};

/// What fitting one object did.
struct ObjectFitSummary {
  int id = 0;                                         ///< object id
  int points = 0;                                     ///< finite points of the object
  int iterations = 0;                                 ///< iterations that produced at least one fit
  int redraws = 0;                                    ///< degenerate samples that were redrawn
  std::array<int, kPrimitiveTypeCount> hypotheses{};  ///< valid fits per type
  std::array<int, kPrimitiveTypeCount> wins{};        ///< iterations won per type
  std::array<int, kPrimitiveTypeCount> weighted{};    ///< hypotheses averaged per type
  double seconds = 0.0;                               ///< wall time of the object's fit, s
  std::string problem;                                ///< why the object is unfit (empty when fit)
};

/// What fitting a scene did.
struct FitSummary {
  std::vector<ObjectFitSummary> objects;  ///< in the scene's object order
  int threads = 0;                        ///< worker threads used
  double seconds = 0.0;                   ///< wall time, s

  /// One line per object (id, points, wins, hypotheses, time or problem) and a total line.
  std::string BriefReport() const;
};

/// Fits one object. `gravity` (frame C, any non-zero length) orients boxes seen from one face and
/// makes "up" in the canonical form of the means; `table` bounds the extents and receives
/// resting objects. `depth`, when given, is what the camera saw (normally
/// DepthImage::fromCloud of the scene's cloud); when null the free space is that of this object
/// alone on the table (its points projected with Kinect intrinsics, the table plane behind).
/// Problems with the object (too few points, no valid hypothesis) are reported in the result
/// (fit = false, `problem`), never thrown. `summary`, when given, receives the statistics.
/// @throws InputError for invalid options, an unusable table or a zero / non-finite gravity.
ObjectDistribution fitObject(const ObjectPoints& object, const Table& table,
                             const Eigen::Vector3d& gravity, const FitterOptions& options, Rng& rng,
                             const DepthImage* depth = nullptr,
                             ObjectFitSummary* summary = nullptr);

/// All hypotheses of one object (the raw material of fitObject, for tests and diagnostics):
/// per type, every valid fit in iteration order; hidden extents are filled for all of them.
/// `wins` receives the iterations won per type (if not null).
/// @throws as fitObject; an object with too few points gives no hypotheses.
std::array<std::vector<Hypothesis>, kPrimitiveTypeCount> generateHypotheses(
    const ObjectPoints& object, const Table& table, const Eigen::Vector3d& gravity,
    const FitterOptions& options, Rng& rng, const DepthImage* depth = nullptr,
    std::array<int, kPrimitiveTypeCount>* wins = nullptr);

/// Fits every object of `scene` in parallel (options.threads workers; object o uses the
/// generator seeded with splitSeed(options.seed, o's id), so the result does not depend on the
/// thread count). The free space comes from the scene's cloud. The result carries the scene's
/// source, table and gravity. `summary`, when given, receives the statistics; `progress`, when
/// given, is called (serialized, from the worker threads) as each object is done.
/// `other_obstacles`: observed volumes of objects of the scene that are not fitted here (frame C;
/// re-perception passes the kept fits' best hypotheses); they bound the hidden extents as the
/// fitted objects' own observed volumes do.
/// @throws InputError for invalid options or an unusable table / gravity.
ProbabilisticScene fitScene(const PointCloudScene& scene, const FitterOptions& options,
                            FitSummary* summary = nullptr,
                            const std::function<void(const ObjectFitSummary&)>& progress = {},
                            const std::vector<Primitive>& other_obstacles = {});

}  // namespace cairn::perception

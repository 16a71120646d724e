#pragma once
/// @file
/// Re-perception after a removal: what did not change keeps its fit. An object of the new cloud
/// keeps its previous ObjectDistribution when the previous cloud saw it on nearly the same pixels
/// (organized clouds of one camera, ObjectPoints::pixel: the pixel sets' intersection is at
/// least min_pixel_overlap of their union) and nearly every common pixel's depth agrees within
/// the sensor's noise (a fraction min_depth_agreement of them):
///     |z_new - z_old| <= noise_sigmas * sqrt(2) * sigma(z) + 2 q(z),
/// sigma the Kinect v1 axial noise at the surface's incidence angle (from the previous points of
/// the pixel's right and lower neighbours; cairn/perception/depth_image.h), q(z) = k z^2 the
/// disparity quantization step (k = quantization_k; 0 turns it off). Every other object (one the
/// removal uncovered, moved, or one not seen before, or one next to such a change in the image,
/// see ReperceptionOptions::neighbour_distance) is fitted again with the fitter options; the
/// fitter's per-object seeds (splitSeed(seed, id)), and the kept objects' best hypotheses passed
/// as obstacles of the hidden extents, make a refitted object's result the one a fresh fit of the
/// whole cloud would give (up to the kept objects' own noise). Kept fits were made against the
/// previous cloud's table and free space; the table itself is kept too when the new table
/// points still lie on it (sceneFromCloudKeepingTable), so that the scene is fitted against the
/// one table.
///
/// With the fitter's memory of the previous step (cairn/perception/fit_memory.h), an object
/// whose own points did not change but that is fitted again because a change lies next to it is
/// completed from its memory instead of a new RANSAC: its fits, made from its points (the same
/// within the noise), are kept; table contact, scores, weights and hidden extents are computed
/// again against the new depth image, table and obstacles (ReperceptionReport::recompleted).
/// Objects whose points changed, or that were not seen before, are fitted again from scratch.
///
/// Frames: camera frame C, metres.

#include <string>
#include <vector>

#include "cairn/core/table.h"
#include "cairn/perception/fit_memory.h"
#include "cairn/perception/point_cloud_scene.h"
#include "cairn/perception/probabilistic_scene.h"
#include "cairn/pipeline/pipeline_options.h"

namespace cairn::pipeline {

/// When an object's points count as unchanged (see the file comment).
struct ReperceptionOptions {
  double noise_sigmas = 4.0;          ///< > 0
  double quantization_k = 2.85e-3;    ///< 1/m, >= 0 (the Kinect's inverse-depth step)
  double min_pixel_overlap = 0.98;    ///< in (0, 1]: |common pixels| / |union| (see below)
  /// px, in [0, 16]: a pixel of one step only that lies within this many pixels (in both image
  /// directions) of the other step's pixels of the object counts as common: the sensor's noise
  /// at the silhouette (mixed and flipped edge pixels), not a change. 0: only common pixels.
  int silhouette_pixels = 1;
  double min_depth_agreement = 0.99;  ///< in (0, 1]: common pixels within the bound
  /// m, >= 0: an object is also fitted again when, in the image, a changed pixel (of an object
  /// that changed or is gone) lies within this distance of its pixels (at its depth): its
  /// hidden extents may have been bounded by what changed there. The fitter's snap distance.
  double neighbour_distance = 0.03;
  /// The table (sceneFromCloudKeepingTable, mOSD labels): the previous table is kept when at
  /// least this share of the new table points lies within the table fit's distance threshold
  /// of its plane, in (0, 1] ...
  double min_table_inliers = 0.99;
  /// ... the least-squares plane of those points departs from the previous plane by at most
  /// this over the previous table's hull (m, >= 0; the fitted table of a new noise draw
  /// departs by ~0.2 mm), and the new table points' hull lies within the previous hull grown
  /// by the distance threshold.
  double table_tolerance = 0.002;

  /// True when usable; otherwise false with the reason in *why (if not null).
  bool isValid(std::string* why) const;
};

/// Which objects kept their fit.
struct ReperceptionReport {
  std::vector<int> kept;      ///< ids whose previous fit was kept (ascending)
  std::vector<int> refitted;  ///< ids fitted again (ascending)
  /// The refitted ids completed from the previous memory (unchanged points next to a change;
  /// ascending, a subset of `refitted`).
  std::vector<int> recompleted;
  double fit_seconds = 0.0;   ///< wall time of fitting the refitted objects
};

/// The scene of a new cloud of the same camera, as sceneFromCloud, keeping `previous_table`
/// (the previous step's) when the new table points still lie on it (see ReperceptionOptions:
/// the table's plane did not move and it shows no new extent): the table's RANSAC fit is the
/// largest single cost of perceiving a cloud, and the kept fits were made against that table.
/// Otherwise, and for label schemes other than mOSD (whose table fit also picks the table
/// points), the table is fitted as by sceneFromCloud. `table_kept`, when given, says which.
/// @throws InputError as sceneFromCloud, or for invalid reperception options.
perception::PointCloudScene sceneFromCloudKeepingTable(PointCloud cloud, std::string source,
                                                       const Table& previous_table,
                                                       const PipelineOptions& options,
                                                       const ReperceptionOptions& reuse = {},
                                                       bool* table_kept = nullptr);

/// The probabilistic scene of `cloud` reusing `previous` (the fit of `previous_cloud`) where the
/// points did not change (see the file comment); the table and gravity are the new cloud's.
/// `previous_memory`, when given, is the fitter's memory of `previous` (objects without one
/// made with options.fit are fitted again from scratch); `memory`, when given, receives the memory of the result
/// (kept objects carry theirs over), for the next step.
/// @throws InputError for invalid fitter or reperception options.
perception::ProbabilisticScene refit(const perception::PointCloudScene& cloud,
                                     const perception::PointCloudScene& previous_cloud,
                                     const perception::ProbabilisticScene& previous,
                                     const PipelineOptions& options,
                                     const ReperceptionOptions& reuse = {},
                                     ReperceptionReport* report = nullptr,
                                     const perception::FitMemory* previous_memory = nullptr,
                                     perception::FitMemory* memory = nullptr);

/// pipeline::fit (options.fit), keeping the fitter's memory in `*memory` (not null) for refit.
/// @throws InputError for invalid fitter options.
perception::ProbabilisticScene fitWithMemory(const perception::PointCloudScene& cloud,
                                             const PipelineOptions& options,
                                             perception::FitMemory* memory,
                                             perception::FitSummary* summary = nullptr);

}  // namespace cairn::pipeline

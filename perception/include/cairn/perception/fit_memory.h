#pragma once
/// @file
/// What a fit keeps of its objects for re-perception (cairn/pipeline/reperception.h), and the
/// fit that completes objects from it.
///
/// The modified RANSAC (primitive_fitter.h) works in two parts. What depends on an object's own
/// points only: the scoring and completion subsamples, the surface normals and the minimal
/// samples, and each iteration's fits (box orientation and extents, cylinder readings, sphere),
/// completed from the points: most of a fit's work. What depends on the rest of the scene: table
/// contact (touchTable reads the depth image around the object), hence each fit's score and the
/// iteration's winner, and the second stage's hidden extents (free space of the depth image,
/// the other objects' observed volumes). FitMemory keeps the first part of every fitted object
/// (its fits before table contact, its scoring and completion points).
///
/// Completing an object from its memory (fitSceneWithMemory's `recomplete`) repeats the second
/// part against the new scene: table contact against the new depth image and table, the scores
/// on the kept scoring points, the winners, P(type), the Boltzmann weights and the hidden extents
/// against the new depth image and obstacles. Its result is exactly a fresh fit (the same seed)
/// of the points the memory was made from, fitted into the new scene (with the gravity the
/// memory was made with, which orients its boxes); it is valid for an object
/// whose points are the same within the sensor's noise while its surroundings changed (an
/// object next to a removal). An object whose points changed must be fitted again.
///
/// A memory holds for the fitter options it was made with (all but `threads`); the fits of other
/// options are not those of the memory. The memory is not part of the probabilistic scene and
/// is never serialized; it costs about 80-100 kB per object (copies share it: a kept object's
/// memory is carried over).
///
/// Frame: the camera frame C, metres.

#include <cstddef>
#include <map>
#include <memory>
#include <vector>

#include "cairn/core/primitive.h"
#include "cairn/perception/point_cloud_scene.h"
#include "cairn/perception/primitive_fitter.h"
#include "cairn/perception/probabilistic_scene.h"

namespace cairn::perception {

namespace detail {
struct ObjectMemory;  // defined by the fitter (perception/src/fit_memory.h)
}

/// The first part of the fits of a scene's objects, by object id (see the file comment).
/// Copies share the objects' memory (it is immutable).
struct FitMemory {
  std::map<int, std::shared_ptr<const detail::ObjectMemory>> objects;

  /// Whether `id` has a memory made with `options` (threads aside).
  bool holds(int id, const FitterOptions& options) const;
  /// Bytes held by the objects' memory (approximate: the containers' payload).
  std::size_t bytes() const;
};

/// fitScene (primitive_fitter.h), keeping every fitted object's memory in `*memory` (when not
/// null), and completing each object of `recomplete` (ids of `scene`'s objects, each with a
/// memory in `previous`) from its previous memory instead of a new RANSAC (see the file
/// comment; its points in `scene` are not used, its memory is carried over into `*memory`);
/// each must hold for `options` (FitMemory::holds).
/// Objects not in `recomplete` are fitted as fitScene fits them; the results do not depend on
/// the thread count.
/// @throws InputError as fitScene, or when an id of `recomplete` is not an object of `scene`
///         or has no memory in `previous` made with `options` (or `previous` is null).
ProbabilisticScene fitSceneWithMemory(const PointCloudScene& scene, const FitterOptions& options,
                                      FitMemory* memory, const FitMemory* previous = nullptr,
                                      const std::vector<int>& recomplete = {},
                                      const std::vector<Primitive>& other_obstacles = {},
                                      FitSummary* summary = nullptr);

}  // namespace cairn::perception

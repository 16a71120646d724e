#pragma once
// The memory of one object's fit (cairn/perception/fit_memory.h): what its RANSAC made from the
// object's own points, before anything that reads the rest of the scene.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "cairn/core/primitive.h"
#include "cairn/perception/primitive_fitter.h"

namespace cairn::perception::detail {

struct ObjectMemory {
  FitterOptions options;                    // the options the fits were made with
  int point_count = 0;                      // finite points of the object
  std::string problem;                      // non-empty: the object could not be fitted
  std::vector<Eigen::Vector3d> scoring;     // the scoring points (frame C, m)
  std::vector<Eigen::Vector3d> completion;  // the completion points
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  int redraws = 0;  // degenerate samples redrawn
  // The fits of every iteration that produced one, before table contact: iteration k's fits
  // of type t are counts[k][t] consecutive entries of `fits`, iterations in order, types in
  // order within an iteration.
  std::vector<Primitive> fits;
  std::vector<std::array<std::uint8_t, 3>> counts;

  /// Whether the fits are those of `o` (every option but the thread count).
  bool madeWith(const FitterOptions& o) const;

  std::size_t bytes() const {
    return sizeof(*this) + (scoring.capacity() + completion.capacity()) * sizeof(Eigen::Vector3d) +
           fits.capacity() * sizeof(Primitive) + counts.capacity() * sizeof(counts[0]) +
           problem.capacity();
  }
};

}  // namespace cairn::perception::detail

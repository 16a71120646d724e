#include "cairn/perception/fit_memory.h"

#include "fit_memory.h"

namespace cairn::perception {

namespace detail {

bool ObjectMemory::madeWith(const FitterOptions& o) const {
  const FitterOptions& m = options;
  return m.iterations == o.iterations && m.beta == o.beta &&
         m.inlier_threshold == o.inlier_threshold && m.scoring_points == o.scoring_points &&
         m.completion_points == o.completion_points && m.sample_pool == o.sample_pool &&
         m.normal_radius == o.normal_radius && m.normal_neighbors == o.normal_neighbors &&
         m.min_points == o.min_points && m.max_redraws == o.max_redraws &&
         m.min_radius == o.min_radius && m.max_radius == o.max_radius && m.min_size == o.min_size &&
         m.table_snap_distance == o.table_snap_distance &&
         m.max_hidden_extension == o.max_hidden_extension && m.extension_step == o.extension_step &&
         m.free_space_margin == o.free_space_margin && m.seed == o.seed;
}

}  // namespace detail

bool FitMemory::holds(int id, const FitterOptions& options) const {
  const auto it = objects.find(id);
  return it != objects.end() && it->second && it->second->madeWith(options);
}

std::size_t FitMemory::bytes() const {
  std::size_t n = 0;
  for (const auto& [id, o] : objects)
    if (o) n += o->bytes();
  return n;
}

}  // namespace cairn::perception

#pragma once
/// @file
/// One parallel loop for cairn's libraries: the objects of a fit (perception/primitive_fitter)
/// and the contacts of sampled scenes (reasoning/equilibrium_model).

#include <cstddef>
#include <functional>
#include <vector>

namespace cairn {

/// Runs body(i) for every i in [0, n) on up to `threads` workers (0 or less: one per core; never
/// more than n), the calling thread being one of them; indices are handed out one at a time in
/// the order `order` (a permutation of [0, n); empty: ascending), so costly items can go first.
/// Which worker runs which index is not fixed: body must write only to its own index's results.
/// When a body throws, the workers stop taking indices and the first exception is rethrown once
/// every worker has stopped. @throws std::logic_error when `order` is neither empty nor of size
/// n; whatever body throws.
void parallelFor(std::size_t n, int threads, const std::function<void(std::size_t)>& body,
                 const std::vector<std::size_t>& order = {});

}  // namespace cairn

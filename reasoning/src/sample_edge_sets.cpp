#include "cairn/reasoning/sample_edge_sets.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "cairn/core/error.h"

namespace cairn::reasoning {

void SampleEdgeSets::clear() {
  offsets_.clear();
  indices_.clear();
  edge_bound_ = 0;
}

void SampleEdgeSets::reserve(std::size_t samples, std::size_t entries) {
  offsets_.reserve(samples + 1);
  indices_.reserve(entries);
}

void SampleEdgeSets::append(const std::uint32_t* first, const std::uint32_t* last) {
  for (const std::uint32_t* k = first; k != last; ++k) {
    if (k != first && !(k[-1] < *k)) {
      throw std::logic_error("SampleEdgeSets::append: indices not strictly ascending");
    }
  }
  if (indices_.size() + static_cast<std::size_t>(last - first) >
      std::numeric_limits<std::uint32_t>::max()) {
    throw std::logic_error("SampleEdgeSets::append: more than 2^32 - 1 entries");
  }
  if (offsets_.empty()) offsets_.push_back(0);
  indices_.insert(indices_.end(), first, last);
  offsets_.push_back(static_cast<std::uint32_t>(indices_.size()));
  if (first != last) edge_bound_ = std::max<std::size_t>(edge_bound_, last[-1] + std::size_t{1});
}

void SampleEdgeSets::assign(const std::vector<std::uint32_t>& offsets,
                            const std::vector<std::uint32_t>& indices, std::size_t samples,
                            std::size_t edge_count) {
  clear();
  if (offsets.empty()) {
    throwInputErrorUnless(indices.empty(), "edge indices without offsets");
    return;
  }
  // Error strings are built only on failure: this runs on every received graph.
  if (offsets.size() != samples + 1) {
    throw InputError("offsets: " + std::to_string(offsets.size()) + " offsets for " +
                     std::to_string(samples) + " samples (need samples + 1)");
  }
  if (offsets.front() != 0 || offsets.back() != indices.size()) {
    throw InputError("offsets: must run from 0 to the index count " +
                     std::to_string(indices.size()));
  }
  for (std::size_t i = 0; i + 1 < offsets.size(); ++i) {
    if (offsets[i] > offsets[i + 1]) {
      throw InputError("offsets: decreasing at sample " + std::to_string(i));
    }
  }
  offsets_ = offsets;
  indices_ = indices;
  const std::size_t n = indices_.size();
  const std::uint32_t* a = indices_.data();
  // Whole-array passes that vectorize (plain SSE2 has signed 32-bit compares only, hence the
  // sign check first): the number of neighbours that are not ascending, of which only those
  // where a sample starts are allowed. Any other descent means a sample to sort (or a repeat),
  // left to the per-sample path; so is an index at or beyond the edge count.
  std::uint32_t bits = 0;
  for (std::size_t k = 0; k < n; ++k) bits |= a[k];
  bool checked = bits <= static_cast<std::uint32_t>(std::numeric_limits<std::int32_t>::max());
  if (checked) {
    const std::int32_t* v = reinterpret_cast<const std::int32_t*>(a);
    std::uint32_t descents = 0;  // n < 2^32: it is the last offset
    for (std::size_t k = 1; k < n; ++k) descents += v[k - 1] >= v[k] ? 1u : 0u;
    for (std::size_t i = 1; i < samples && descents > 0; ++i) {
      const std::uint32_t start = offsets_[i];
      if (start == 0 || start >= n || start == offsets_[i - 1]) continue;  // not a new boundary
      if (a[start - 1] >= a[start]) --descents;
    }
    checked = descents == 0;
  }
  if (!checked) checkSamples(samples, edge_count);  // sorts, or throws
  // Every sample is ascending now: its largest index is its last.
  std::uint32_t largest = 0;
  for (std::size_t i = 0; i < samples; ++i) {
    if (offsets_[i + 1] > offsets_[i]) largest = std::max(largest, a[offsets_[i + 1] - 1]);
  }
  if (n > 0 && largest >= edge_count) checkSamples(samples, edge_count);  // throws
  edge_bound_ = n == 0 ? 0 : std::size_t{largest} + 1;
}

void SampleEdgeSets::checkSamples(std::size_t samples, std::size_t edge_count) {
  for (std::size_t i = 0; i < samples; ++i) {
    std::uint32_t* first = indices_.data() + offsets_[i];
    std::uint32_t* last = indices_.data() + offsets_[i + 1];
    bool ascending = true;
    for (std::uint32_t* k = first; k != last; ++k) {
      if (*k >= edge_count) {
        const std::uint32_t bad = *k;
        clear();
        throw InputError("sample " + std::to_string(i) + ": edge index " + std::to_string(bad) +
                         " outside the edge list");
      }
      if (k != first && !(k[-1] < *k)) ascending = false;
    }
    if (!ascending) {  // a set in another order: sort it, then repeats are neighbours
      std::sort(first, last);
      if (std::adjacent_find(first, last) != last) {
        clear();
        throw InputError("sample " + std::to_string(i) + ": an edge repeats");
      }
    }
  }
}

}  // namespace cairn::reasoning

#pragma once
/// @file
/// The per-sample edge sets of a support graph, flat: one array of edge indices and per-sample
/// offsets into it (sample i's edges are indices[offsets[i]] .. indices[offsets[i + 1] - 1]).
///
/// An index names an edge of the graph's edge list (SupportGraph::edges, sorted by (supporter,
/// supported)), so a sample's ascending indices are its edges in (supporter, supported) order.
/// Invariants: offsets are empty (no samples recorded) or samples + 1 non-decreasing values
/// from 0 to the index count; each sample's indices are strictly ascending. Building or
/// replacing the sets reuses the storage (no allocation once the capacity is there); checks
/// are O(size).

#include <cstddef>
#include <cstdint>
#include <vector>

#include "cairn/core/precondition.h"

namespace cairn::reasoning {

/// See the file comment.
class SampleEdgeSets {
 public:
  /// One sample's edges: strictly ascending indices into the graph's edge list.
  class Sample {
   public:
    Sample(const std::uint32_t* first, const std::uint32_t* last) : first_(first), last_(last) {}
    const std::uint32_t* begin() const { return first_; }
    const std::uint32_t* end() const { return last_; }
    std::size_t size() const { return static_cast<std::size_t>(last_ - first_); }
    bool empty() const { return first_ == last_; }
    std::uint32_t operator[](std::size_t k) const { return first_[k]; }

   private:
    const std::uint32_t* first_;
    const std::uint32_t* last_;
  };

  /// No samples recorded.
  SampleEdgeSets() = default;

  /// Number of samples recorded (0 when none are).
  std::size_t size() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }
  /// True when no samples are recorded.
  bool empty() const { return offsets_.empty(); }
  /// Sample i's edges. @pre i < size() (checked: std::logic_error).
  Sample operator[](std::size_t i) const {
    requirePrecondition(i < size(), "SampleEdgeSets: sample index < size()");
    return {indices_.data() + offsets_[i], indices_.data() + offsets_[i + 1]};
  }
  /// Total number of (sample, edge) entries.
  std::size_t entries() const { return indices_.size(); }
  /// 1 + the largest index of any sample (0 when there is none): every index is below it, so
  /// the sets fit an edge list of at least this many edges.
  std::size_t edgeBound() const { return edge_bound_; }

  /// The flat arrays (see the file comment); offsets() is empty when no samples are recorded.
  const std::vector<std::uint32_t>& offsets() const { return offsets_; }
  const std::vector<std::uint32_t>& indices() const { return indices_; }

  /// Forgets the samples (keeps the storage).
  void clear();
  /// Reserves storage for `samples` samples with `entries` entries in all.
  void reserve(std::size_t samples, std::size_t entries);
  /// Appends one sample with the edges [first, last).
  /// @throws std::logic_error unless they are strictly ascending (a caller's bug).
  void append(const std::uint32_t* first, const std::uint32_t* last);

  /// Replaces the sets by the flat arrays of a received sample (a message, a file): `offsets`
  /// empty (then `indices` must be too) or samples + 1 values. Each sample's indices are
  /// sorted when they are not (a sample is a set). The storage is reused.
  /// @throws InputError naming the problem (and leaves the sets empty): offsets neither empty
  ///         nor samples + 1, not from 0 to indices.size(), or decreasing; an index >=
  ///         edge_count ("outside the edge list"); an index repeated within a sample.
  void assign(const std::vector<std::uint32_t>& offsets, const std::vector<std::uint32_t>& indices,
              std::size_t samples, std::size_t edge_count);

  bool operator==(const SampleEdgeSets& o) const {
    return offsets_ == o.offsets_ && indices_ == o.indices_;
  }
  bool operator!=(const SampleEdgeSets& o) const { return !(*this == o); }

 private:
  // The per-sample checks of assign (index range, sorting a sample given in another order,
  // repeats), for arrays the whole-array passes did not clear.
  void checkSamples(std::size_t samples, std::size_t edge_count);

  std::vector<std::uint32_t> offsets_;
  std::vector<std::uint32_t> indices_;
  std::size_t edge_bound_ = 0;
};

}  // namespace cairn::reasoning

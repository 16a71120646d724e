#pragma once
// Object id -> position in a scene's object list, as a vector of (id, position) sorted by id:
// a few objects and one look-up per contact per sampled scene, where a std::map's nodes cost
// more than the search. Private to reasoning/src.
#include <algorithm>
#include <climits>
#include <utility>
#include <vector>

namespace cairn::reasoning::detail {

class ObjectIndex {
 public:
  /// Forgets the ids (keeps the storage) and reserves room for `objects`.
  void reset(std::size_t objects) {
    entries_.clear();
    entries_.reserve(objects);
  }
  /// The object at `position` has `id`. Call finish() after the last.
  void add(int id, int position) { entries_.emplace_back(id, position); }
  /// Sorts the ids; of a repeated id the last position added counts (as map[id] = position).
  void finish() {
    std::stable_sort(entries_.begin(), entries_.end(),
                     [](const auto& x, const auto& y) { return x.first < y.first; });
    std::size_t unique = 0;
    for (std::size_t i = 0; i < entries_.size(); ++i) {
      if (i + 1 < entries_.size() && entries_[i + 1].first == entries_[i].first) continue;
      entries_[unique++] = entries_[i];
    }
    entries_.resize(unique);
  }
  /// The position of object `id`, or -1.
  int find(int id) const {
    auto it = std::lower_bound(entries_.begin(), entries_.end(), std::make_pair(id, INT_MIN));
    return it != entries_.end() && it->first == id ? it->second : -1;
  }

 private:
  std::vector<std::pair<int, int>> entries_;  // (id, position), sorted by id after finish()
};

}  // namespace cairn::reasoning::detail

#include "cairn/reasoning/stability_model.h"

#include <algorithm>
#include <bitset>

namespace cairn::reasoning {

const std::uint64_t* InstabilityMap::row(int i) const {
  if (!(objects & objectBit(i))) return nullptr;
  const int before = std::bitset<64>(objects & (objectBit(i) - 1)).count();
  return rows.data() + static_cast<std::size_t>(before) * words;
}

int StabilityModel::indexOf(int id) const {
  const auto& ids = objectIds();
  auto it = std::lower_bound(ids.begin(), ids.end(), id);
  return it != ids.end() && *it == id ? static_cast<int>(it - ids.begin()) : -1;
}

ObjectMask StabilityModel::allObjects() const {
  const int n = static_cast<int>(objectIds().size());
  return n >= 64 ? ~ObjectMask{0} : objectBit(n) - 1;
}

bool StabilityModel::isClosedGroup(ObjectMask group) const {
  const std::vector<ObjectMask> links = interactions();
  group &= allObjects();
  for (ObjectMask g = group; g; g &= g - 1) {
    if (links[__builtin_ctzll(g)] & ~group) return false;
  }
  return true;
}

std::vector<ObjectMask> StabilityModel::independentGroups() const {
  const std::vector<ObjectMask> links = interactions();
  const int n = static_cast<int>(objectIds().size());
  std::vector<ObjectMask> groups;
  ObjectMask assigned = 0;
  for (int i = 0; i < n; ++i) {
    if (assigned & objectBit(i)) continue;
    ObjectMask group = objectBit(i), frontier = objectBit(i);
    while (frontier) {
      const int o = __builtin_ctzll(frontier);
      frontier &= frontier - 1;
      const ObjectMask fresh = links[o] & ~group;
      group |= fresh;
      frontier |= fresh;
    }
    assigned |= group;
    groups.push_back(group);
  }
  return groups;
}

}  // namespace cairn::reasoning

#include "cairn/reasoning/standing.h"

#include <algorithm>
#include <string>

#include "cairn/core/error.h"

namespace cairn::reasoning {

double interpenetrationTolerance(const ContactOptions& options) { return 2.0 * options.delta; }

bool interpenetrates(const Contact& c, const ContactOptions& options) {
  return c.body_a != kTableId && c.distance < -interpenetrationTolerance(options);
}

namespace {

bool isFixed(const SupportRelation& relation, int id) {
  const ObjectSupport* o = relation.find(id);
  return o != nullptr && o->fixed;
}

}  // namespace

std::vector<int> unbalancedObjects(const SupportRelation& relation) {
  std::vector<int> out;
  for (const ObjectSupport& o : relation.objects) {
    if (!o.at_rest_known) {  // the message only on failure: once per object and sample
      throw InputError("standing: whether object " + std::to_string(o.id) +
                       " is at rest is unknown (analyse with SupportAnalysisOptions::check_rest)");
    }
    // A movable object in a fixed (braced) one: a pair whose fixed object is at rest.
    bool in_fixed = false;
    for (int other : o.interpenetrated) {
      in_fixed = in_fixed || (!o.fixed && isFixed(relation, other));
    }
    if (!o.at_rest || in_fixed) out.push_back(o.id);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::pair<int, int>> interpenetratingPairs(const SupportRelation& relation) {
  std::vector<std::pair<int, int>> out;
  for (const ObjectSupport& o : relation.objects) {
    for (int other : o.interpenetrated) {
      if (o.id < other && !o.fixed && !isFixed(relation, other)) out.emplace_back(o.id, other);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<int> objectsNotAtRest(const std::vector<int>& unbalanced,
                                  const std::vector<std::pair<int, int>>& pairs,
                                  const std::vector<int>& left_out) {
  auto out_of_it = [&](int id) {
    return std::binary_search(left_out.begin(), left_out.end(), id);
  };
  std::vector<int> out;
  for (int id : unbalanced) {
    if (!out_of_it(id)) out.push_back(id);
  }
  for (const auto& [a, b] : pairs) {
    out.push_back(a);  // excused or not: a solid body all the same
    out.push_back(b);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<int> objectsNotAtRest(const SupportRelation& relation,
                                  const std::vector<int>& left_out) {
  return objectsNotAtRest(unbalancedObjects(relation), interpenetratingPairs(relation), left_out);
}

bool sceneStands(const SupportRelation& relation) { return objectsNotAtRest(relation).empty(); }

}  // namespace cairn::reasoning

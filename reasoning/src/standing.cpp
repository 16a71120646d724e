#include "cairn/reasoning/standing.h"

#include <string>

#include "cairn/core/error.h"

namespace cairn::reasoning {

std::vector<int> objectsNotAtRest(const SupportRelation& relation) {
  std::vector<int> out;
  for (const ObjectSupport& o : relation.objects) {
    if (!o.at_rest_known) {  // the message only on failure: once per object and sample
      throw InputError("standing: whether object " + std::to_string(o.id) +
                       " is at rest is unknown (analyse with SupportAnalysisOptions::check_rest)");
    }
    if (!o.at_rest) out.push_back(o.id);
  }
  return out;
}

bool sceneStands(const SupportRelation& relation) { return objectsNotAtRest(relation).empty(); }

}  // namespace cairn::reasoning

#include "cairn/reasoning/removal_plan_objects.h"

#include <algorithm>
#include <iterator>
#include <set>
#include <string>

#include "cairn/core/error.h"

namespace cairn::reasoning {
namespace {

std::string idList(const std::set<int>& ids) {
  std::string s;
  for (int id : ids) s += (s.empty() ? "" : ",") + std::to_string(id);
  return s.empty() ? "-" : s;
}

}  // namespace

void checkPlanObjects(const RemovalPlan& plan, const std::vector<int>& objects) {
  const std::set<int> known(objects.begin(), objects.end());
  const auto unknown = [&](int id, const std::string& where) {
    throwInputErrorUnless(known.count(id) > 0, [&] {
      return "removal plan " + where + ": object " + std::to_string(id) +
             " is not an object of the scene (objects: " + idList(known) +
             "; a plan of another scene?)";
    });
  };
  if (!plan.objects.empty()) {
    const std::set<int> listed(plan.objects.begin(), plan.objects.end());
    throwInputErrorUnless(listed == known, [&] {
      return "removal plan objects (" + idList(listed) + ") are not the scene's objects (" +
             idList(known) + ")";
    });
  }
  if (plan.task.kind == RemovalTask::Kind::kRetrieve) unknown(plan.task.target, "task.target");
  std::set<int> removed;
  for (std::size_t i = 0; i < plan.steps.size(); ++i) {
    const RemovalStep& s = plan.steps[i];
    const std::string where = "steps[" + std::to_string(i) + "]";
    unknown(s.remove, where + ".remove");
    for (int b : s.brace) {
      unknown(b, where + ".brace");
      throwInputErrorUnless(!removed.count(b), [&] {
        return "removal plan " + where + ".brace: object " + std::to_string(b) +
               " was removed in an earlier step";
      });
    }
    for (int r : s.release) unknown(r, where + ".release");
    throwInputErrorUnless(removed.insert(s.remove).second, [&] {
      return "removal plan " + where + ".remove: object " + std::to_string(s.remove) +
             " was removed in an earlier step";
    });
  }
  if (!plan.complete) return;
  if (plan.task.kind == RemovalTask::Kind::kClear) {
    std::set<int> left;
    std::set_difference(known.begin(), known.end(), removed.begin(), removed.end(),
                        std::inserter(left, left.end()));
    throwInputErrorUnless(left.empty(), [&] {
      return "removal plan: a complete clear-the-table plan that does not remove object(s) " +
             idList(left);
    });
  } else {
    throwInputErrorUnless(!plan.steps.empty() && plan.steps.back().remove == plan.task.target,
                          [&] {
                            return "removal plan: a complete plan to retrieve object " +
                                   std::to_string(plan.task.target) +
                                   " whose last step does not remove it";
                          });
  }
}

}  // namespace cairn::reasoning

#include "cairn/dds/plan_conversion.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "cairn/core/error.h"
#include "cairn/core/scene.h"

namespace cairn::dds {
namespace {

namespace tc = cairn_msgs::msg::TaskRequest_Constants;

std::uint8_t taskCode(reasoning::RemovalTask::Kind kind) {
  return kind == reasoning::RemovalTask::Kind::kClear ? tc::CLEAR_TABLE : tc::RETRIEVE;
}

reasoning::RemovalTask taskFromCode(std::uint8_t code, std::int32_t target,
                                    const std::string& what) {
  if (code == tc::CLEAR_TABLE) return reasoning::RemovalTask::clear();
  throwInputErrorUnless(code == tc::RETRIEVE,
                        what + "task: unknown code " + std::to_string(code) +
                            " (0 clear table, 1 retrieve)");
  throwInputErrorUnless(target > kTableId, what + "target_id: " + std::to_string(target) +
                                               " is not an object id (>= 2)");
  return reasoning::RemovalTask::retrieve(target);
}

void checkProbability(double p, const std::string& field) {
  throwInputErrorUnless(std::isfinite(p) && p >= 0.0 && p <= 1.0,
                        field + ": " + std::to_string(p) + " is not a probability in [0, 1]");
}

void checkString(const std::string& s, const std::string& field, const MessageLimits& limits) {
  throwInputErrorUnless(s.size() <= limits.max_string,
                        field + ": " + std::to_string(s.size()) +
                            " characters, more than the limit " +
                            std::to_string(limits.max_string));
}

std::vector<int> toInts(const std::vector<std::int32_t>& v) { return {v.begin(), v.end()}; }

}  // namespace

cairn_msgs::msg::RemovalPlan toMsg(const reasoning::RemovalPlan& plan, const MessageHeader& header,
                                   std::uint32_t request_id) {
  cairn_msgs::msg::RemovalPlan msg;
  msg.header(toMsg(header));
  msg.request_id(request_id);
  msg.task(taskCode(plan.task.kind));
  msg.target_id(plan.task.kind == reasoning::RemovalTask::Kind::kRetrieve ? plan.task.target : -1);
  msg.objects({plan.objects.begin(), plan.objects.end()});
  for (const reasoning::RemovalStep& step : plan.steps) {
    cairn_msgs::msg::RemovalStep s;
    s.remove(step.remove);
    s.brace({step.brace.begin(), step.brace.end()});
    s.release({step.release.begin(), step.release.end()});
    s.risk(step.risk);
    s.safe(step.safe);
    s.reason(step.reason);
    s.would_move({step.would_move.begin(), step.would_move.end()});
    s.would_move_probability(step.would_move_probability);
    s.at_risk({step.at_risk.begin(), step.at_risk.end()});
    s.at_risk_probability(step.at_risk_probability);
    msg.steps().push_back(std::move(s));
  }
  msg.complete(plan.complete);
  msg.held_at_end({plan.held_at_end.begin(), plan.held_at_end.end()});
  msg.epsilon(plan.epsilon);
  msg.hands(plan.hands);
  msg.samples(plan.samples);
  msg.seed(plan.seed);
  msg.model(plan.model);
  msg.search(plan.search);
  msg.optimal(plan.optimal);
  return msg;
}

PlanMessage fromMsg(const cairn_msgs::msg::RemovalPlan& msg, const MessageLimits& limits) {
  const std::string what = "RemovalPlan: ";
  PlanMessage out;
  out.header = fromMsg(msg.header(), limits);
  out.request_id = msg.request_id();
  reasoning::RemovalPlan& plan = out.plan;
  plan.task = taskFromCode(msg.task(), msg.target_id(), what);

  throwInputErrorUnless(msg.objects().size() <= limits.max_objects,
                        what + "objects: " + std::to_string(msg.objects().size()) +
                            ", more than the limit " + std::to_string(limits.max_objects));
  plan.objects = toInts(msg.objects());
  const std::set<int> known(plan.objects.begin(), plan.objects.end());
  throwInputErrorUnless(known.size() == plan.objects.size(), what + "objects: an id repeats");
  auto checkKnown = [&](int id, const std::string& field) {
    throwInputErrorUnless(known.count(id) == 1,
                          field + ": unknown object id " + std::to_string(id));
  };
  if (plan.task.kind == reasoning::RemovalTask::Kind::kRetrieve)
    checkKnown(plan.task.target, what + "target_id");

  throwInputErrorUnless(msg.hands() >= 1, what + "hands: " + std::to_string(msg.hands()) +
                                              " (need at least 1)");
  plan.hands = msg.hands();
  throwInputErrorUnless(msg.samples() >= 0, what + "samples: negative");
  plan.samples = msg.samples();
  checkProbability(msg.epsilon(), what + "epsilon");
  plan.epsilon = msg.epsilon();
  plan.seed = msg.seed();
  checkString(msg.model(), what + "model", limits);
  checkString(msg.search(), what + "search", limits);
  plan.model = msg.model();
  plan.search = msg.search();
  plan.optimal = msg.optimal();
  plan.complete = msg.complete();

  throwInputErrorUnless(msg.steps().size() <= limits.max_steps,
                        what + "steps: " + std::to_string(msg.steps().size()) +
                            ", more than the limit " + std::to_string(limits.max_steps));
  for (std::size_t k = 0; k < msg.steps().size(); ++k) {
    const cairn_msgs::msg::RemovalStep& s = msg.steps()[k];
    const std::string field = what + "steps[" + std::to_string(k) + "]";
    reasoning::RemovalStep step;
    checkKnown(s.remove(), field + ".remove");
    step.remove = s.remove();
    for (const auto* list : {&s.brace(), &s.release(), &s.would_move(), &s.at_risk()}) {
      throwInputErrorUnless(list->size() <= limits.max_objects,
                            field + ": a list is longer than the object limit");
    }
    throwInputErrorUnless(s.brace().size() <= limits.max_braces,
                          field + ".brace: " + std::to_string(s.brace().size()) +
                              " braces, more than the limit " + std::to_string(limits.max_braces));
    throwInputErrorUnless(static_cast<std::int64_t>(s.brace().size()) <= plan.hands - 1,
                          field + ".brace: " + std::to_string(s.brace().size()) +
                              " braces, more than hands - 1 = " + std::to_string(plan.hands - 1));
    for (int id : s.brace()) {
      checkKnown(id, field + ".brace");
      throwInputErrorUnless(id != step.remove, field + ".brace: braces the removed object " +
                                                   std::to_string(id));
    }
    for (int id : s.release()) checkKnown(id, field + ".release");
    for (int id : s.would_move()) checkKnown(id, field + ".would_move");
    for (int id : s.at_risk()) checkKnown(id, field + ".at_risk");
    throwInputErrorUnless(s.would_move().size() == s.would_move_probability().size(),
                          field + ": would_move and would_move_probability differ in length");
    throwInputErrorUnless(s.at_risk().size() == s.at_risk_probability().size(),
                          field + ": at_risk and at_risk_probability differ in length");
    checkProbability(s.risk(), field + ".risk");
    for (double p : s.would_move_probability()) checkProbability(p, field + ".would_move_probability");
    for (double p : s.at_risk_probability()) checkProbability(p, field + ".at_risk_probability");
    checkString(s.reason(), field + ".reason", limits);
    step.brace = toInts(s.brace());
    step.release = toInts(s.release());
    step.risk = s.risk();
    step.safe = s.safe();
    step.reason = s.reason();
    step.would_move = toInts(s.would_move());
    step.would_move_probability = s.would_move_probability();
    step.at_risk = toInts(s.at_risk());
    step.at_risk_probability = s.at_risk_probability();
    plan.steps.push_back(std::move(step));
  }
  throwInputErrorUnless(msg.held_at_end().size() <= limits.max_objects,
                        what + "held_at_end: longer than the object limit");
  for (int id : msg.held_at_end()) checkKnown(id, what + "held_at_end");
  plan.held_at_end = toInts(msg.held_at_end());
  return out;
}

cairn_msgs::msg::TaskRequest toMsg(const TaskRequest& request) {
  cairn_msgs::msg::TaskRequest msg;
  msg.header(toMsg(request.header));
  msg.request_id(request.request_id);
  msg.task(taskCode(request.task.kind));
  msg.target_id(request.task.kind == reasoning::RemovalTask::Kind::kRetrieve ? request.task.target
                                                                             : -1);
  return msg;
}

TaskRequest fromMsg(const cairn_msgs::msg::TaskRequest& msg, const MessageLimits& limits) {
  TaskRequest request;
  request.header = fromMsg(msg.header(), limits);
  request.request_id = msg.request_id();
  request.task = taskFromCode(msg.task(), msg.target_id(), "TaskRequest: ");
  return request;
}

}  // namespace cairn::dds

#include "cairn/eval/trial_policy.h"

#include "cairn/core/error.h"

namespace cairn::eval {

const char* toString(TrialPolicy policy) {
  switch (policy) {
    case TrialPolicy::kProb:
      return "prob";
    case TrialPolicy::kSteqSp:
      return "steq-sp";
    case TrialPolicy::kSteq:
      return "steq";
    case TrialPolicy::kHeight:
      return "height";
    case TrialPolicy::kRandom:
      return "random";
    case TrialPolicy::kOracle:
      return "oracle";
  }
  return "?";
}

TrialPolicy trialPolicyFromString(const std::string& name) {
  for (TrialPolicy p : {TrialPolicy::kProb, TrialPolicy::kSteqSp, TrialPolicy::kSteq,
                        TrialPolicy::kHeight, TrialPolicy::kRandom, TrialPolicy::kOracle}) {
    if (name == toString(p)) return p;
  }
  throw InputError("unknown policy \"" + name + "\" (prob, steq-sp, steq, height, random, oracle)");
}

bool plans(TrialPolicy policy) {
  return policy != TrialPolicy::kHeight && policy != TrialPolicy::kRandom;
}

std::string PolicyRun::key() const {
  return std::string(toString(policy)) + "/" + std::to_string(hands);
}

}  // namespace cairn::eval

#pragma once
/// @file
/// The policies a clearing trial compares (cairn/eval/clearing_trial.h), all on the same
/// perception of the same true world.

#include <string>

#include "cairn/core/primitive.h"

namespace cairn::eval {
using cairn::toString;  // core's overloads stay visible beside this library's

enum class TrialPolicy {
  kProb,    ///< cairn: the Monte Carlo support graph and the removal planner (braces as planned)
  kSteqSp,  ///< the steq-sp graph of the single best hypothesis, then the same planner
  kSteq,    ///< the steq graph of the single best hypothesis, then the same planner
  kHeight,  ///< the highest perceived object first, no brace (naive pick-and-place)
  kRandom,  ///< a perceived object drawn at random, no brace
  kOracle,  ///< the same planner on the TRUE support graph of the current world (by removal)
};

/// "prob", "steq-sp", "steq", "height", "random", "oracle".
const char* toString(TrialPolicy policy);
/// @throws InputError naming the unknown name and listing the known ones.
TrialPolicy trialPolicyFromString(const std::string& name);
/// Whether the policy plans (and may brace and refuse); height and random do neither.
bool plans(TrialPolicy policy);

/// One policy with its hands (1: no brace; 2: one hand may brace). Height and random use 1.
struct PolicyRun {
  TrialPolicy policy = TrialPolicy::kProb;
  int hands = 2;
  /// "prob/2", "height/1", ...
  std::string key() const;
};

}  // namespace cairn::eval

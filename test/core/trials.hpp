#pragma once
// Trials with known ground truth for the evaluation tests.
#include "dr_strategy/core/eval_report.hpp"

namespace drs::test {

/// A straight trial from (0, 0) along +x, `steps` steps of `dx`: the highway for the first step,
/// then the achiever (switch_step 1).
inline core::TrialRecord straightTrial(int steps, double dx, bool success, bool arrived = false) {
  core::TrialRecord t;
  for (int k = 0; k <= steps; ++k) {
    t.states.push_back(core::WorldState{core::Pose2{k * dx, 0, 0}, {}});
    t.phases.push_back(k <= 1 ? core::Phase::Highway : core::Phase::Achiever);
  }
  t.steps = steps;
  t.success = success;
  t.highway_arrived = arrived;
  t.switch_step = 1;
  return t;
}

}  // namespace drs::test

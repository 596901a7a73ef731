#pragma once
// Random-action experience from any Env into a replay directory (drs collect, and the tests that
// need a world model trained on a world).
#include <cstdint>
#include <string>
#include <vector>

#include "dr_strategy/core/env.hpp"
#include "dr_strategy/core/progress.hpp"

namespace drs::core {

struct CollectOptions {
  std::uint64_t steps = 0;   ///< steps stored (the reset's frame counts as the first)
  std::uint64_t seed = 0;    ///< env.reset's seed and the actions' random stream
  int repeat = 1;            ///< steps each random action (uniform in [-1, 1]) is held
  std::uint64_t chunk = 1000;  ///< steps per replay chunk file
};

/// Walks `env` from env.reset(seed) with random actions and appends every step (image, action,
/// flags, ground-truth state) to replay chunks in `dir`, with `dir`/replay.yaml describing them.
/// An episode boundary continues where the agent is (the step is stored with is_first and a zero
/// action). Returns the visited poses; `progress` (may be null) is updated as it goes.
std::vector<Pose2> collectRandom(Env& env, const CollectOptions& o, const std::string& dir,
                                 Progress* progress = nullptr);

}  // namespace drs::core

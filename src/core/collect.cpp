#include "dr_strategy/core/collect.hpp"

#include <algorithm>
#include <filesystem>
#include <random>
#include <sstream>

#include "dr_strategy/core/atomic_file.hpp"
#include "dr_strategy/core/error.hpp"
#include "dr_strategy/core/replay.hpp"

namespace drs::core {

std::vector<Pose2> collectRandom(Env& env, const CollectOptions& o, const std::string& dir, Progress* progress) {
  if (o.steps < 1) throw InvalidInput("collect: expected at least one step");
  if (o.repeat < 1) throw InvalidInput("collect: repeat must be >= 1, got " + std::to_string(o.repeat));
  ReplayConfig rc;
  rc.image_size = env.imageSize();
  rc.action_dim = env.actionDim();
  rc.chunk = std::max<std::uint64_t>(1, o.chunk);
  rc.capacity = 2 * rc.chunk;  // only the open chunk is needed
  rc.state_dim = static_cast<int>(stateVector(env.state()).size());
  ReplayBuffer rb(rc);
  rb.setSaveDir(dir);
  {
    std::ostringstream meta;
    meta << "world: " << env.name() << "\nimage_size: " << rc.image_size << "\naction_dim: " << rc.action_dim
         << "\nepisode_length: " << env.episodeLength() << "\npolicy: random_uniform\nrepeat: " << o.repeat
         << "\nseed: " << o.seed << "\n";
    atomicWriteText((std::filesystem::path(dir) / "replay.yaml").string(), meta.str());
  }
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  Observation obs = env.reset(o.seed);
  std::vector<float> zero(static_cast<std::size_t>(rc.action_dim), 0.f), action = zero;
  rb.add(obs.image, zero, true, obs.is_last, stateVector(obs.state));
  std::vector<Pose2> visited{obs.state.pose};
  for (std::uint64_t i = 1; i < o.steps; ++i) {
    if ((i - 1) % static_cast<std::uint64_t>(o.repeat) == 0)
      for (auto& x : action) x = u(rng);
    obs = env.step(action);
    // The env marks is_first after an episode boundary; the agent continues from where it is,
    // and the action that led here is recorded as usual (the model resets on is_first).
    rb.add(obs.image, obs.is_first ? zero : action, obs.is_first, obs.is_last, stateVector(obs.state));
    visited.push_back(obs.state.pose);
    if (progress) progress->update(i + 1);
  }
  rb.flush();
  return visited;
}

}  // namespace drs::core

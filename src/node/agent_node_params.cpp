// The dr_strategy node's ~params as a plain struct (navigation's DWAPlannerROS style).
#include "dr_strategy/core/error.hpp"
#include "dr_strategy/node/agent_node.hpp"
#include "dr_strategy/node/params.hpp"

namespace drs::node {

AgentNodeParams AgentNodeParams::fromParams(const ros::NodeHandle& pnh) {
  AgentNodeParams p;
  pnh.param("mode", p.mode, p.mode);
  pnh.param("run", p.run, p.run);
  pnh.param("preset", p.preset, p.preset);
  pnh.param("agent", p.kind, p.kind);
  pnh.param("world", p.world, p.world);
  int frames = static_cast<int>(p.frames), seed = 0;
  pnh.param("frames", frames, frames);
  pnh.param("seed", seed, seed);
  pnh.param("threads", p.threads, p.threads);
  p.overrides = stringList(pnh, "set");
  pnh.param("simulator", p.simulator, p.simulator);
  pnh.param("max_steps", p.max_steps, p.max_steps);
  pnh.param("reach_distance", p.reach_distance, p.reach_distance);
  pnh.param("reload", p.reload, p.reload);
  pnh.param("learn", p.learn, p.learn);
  pnh.param("exit_when_done", p.exit_when_done, p.exit_when_done);
  pnh.param("frame_id", p.frame_id, p.frame_id);
  pnh.param("viz_every", p.viz_every, p.viz_every);
  pnh.param("path_length", p.path_length, p.path_length);
  pnh.param("images_every", p.images_every, p.images_every);
  pnh.param("wait_for_subscribers", p.wait_for_subscribers, p.wait_for_subscribers);
  p.shutdown_when_done = stringList(pnh, "shutdown_when_done");
  auto bad = [&](const char* n, const std::string& v, const char* want) {
    throw core::ConfigError(pnh.resolveName(n), std::string("expected ") + want + ", got " + v);
  };
  if (p.mode != "serve" && p.mode != "train") bad("mode", "'" + p.mode + "'", "serve or train");
  if (p.run.empty()) bad("run", "''", "a run directory");
  if (frames < 0) bad("frames", std::to_string(frames), ">= 0");
  if (seed < 0) bad("seed", std::to_string(seed), ">= 0");
  if (p.max_steps < 0) bad("max_steps", std::to_string(p.max_steps), ">= 0");
  if (!(p.reach_distance > 0)) bad("reach_distance", std::to_string(p.reach_distance), "> 0");
  if (p.viz_every < 1) bad("viz_every", std::to_string(p.viz_every), ">= 1");
  if (p.path_length < 2) bad("path_length", std::to_string(p.path_length), ">= 2");
  if (p.images_every < 1) bad("images_every", std::to_string(p.images_every), ">= 1");
  p.frames = static_cast<std::uint64_t>(frames);
  p.seed = static_cast<std::uint64_t>(seed);
  return p;
}

}  // namespace drs::node

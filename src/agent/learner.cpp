#include "dr_strategy/agent/learner.hpp"

// drs_train: train() over the sim's worlds and the evaluation with map PNGs. The loop itself is
// trainOnEnv in train_loop.cpp (drs_agent).
#include <algorithm>
#include <filesystem>

#include "dr_strategy/agent/episode_runner.hpp"
#include "dr_strategy/core/error.hpp"
#include "dr_strategy/core/image.hpp"
#include "dr_strategy/learn/random.hpp"
#include "dr_strategy/sim/envs.hpp"
#include "dr_strategy/sim/make_env.hpp"
#include "dr_strategy/sim/map.hpp"

namespace drs::agent {

namespace fs = std::filesystem;

int train(const TrainOptions& o, std::ostream& out, TrainHooks hooks) {
  if (o.out.empty()) throw core::InvalidInput("train: --out RUN is required");
  const auto [run, cfg] = runConfigs(o);
  sim::EnvOptions eo;
  eo.image_size = run.world_model.image_size;
  std::unique_ptr<core::Env> env = sim::makeEnv(o.world, eo);
  const int trials = cfg.train.eval_trials;
  if (!hooks.evaluate) hooks.evaluate = [&](Agent& agent, const std::string& dir) {
    auto eval_env = sim::makeEnv(o.world, eo);
    EvalOptions eval;
    eval.trials = trials;
    eval.seed = o.seed;
    return evaluate(agent, *eval_env, eval, dir, out);
  };
  return trainOnEnv(o, *env, out, hooks);
}

core::EvalReport evaluate(Agent& agent, core::Env& env, const EvalOptions& o, const std::string& out_dir, std::ostream& out) {
  const int trials = o.trials > 0 ? o.trials : env.goalTrials();
  const bool near = o.near_radius > 0;
  GoalLimits limits;
  limits.max_steps = o.max_steps;
  limits.achiever_only = near;
  core::EvalReport rep(env.name(), core::startsText(o.near_radius));
  const std::vector<core::Goal>& all = env.goals();
  std::vector<std::size_t> goals;  // the goals to run, by their place in the world
  for (std::size_t i = 0; i < all.size(); ++i)
    if (o.goals.empty() || std::count(o.goals.begin(), o.goals.end(), all[i].name)) goals.push_back(i);
  for (const std::string& name : o.goals)
    if (std::none_of(goals.begin(), goals.end(), [&](std::size_t i) { return all[i].name == name; })) {
      std::string known;
      for (const core::Goal& g : all) known += (known.empty() ? "" : ", ") + g.name;
      throw core::InvalidInput("no goal '" + name + "' in " + env.name() + " (its goals: " + known + ")");
    }
  out << "evaluating " << goals.size() << " goals x " << trials << " trials, "
      << (o.max_steps > 0 ? o.max_steps : env.goalStepLimit()) << " steps each, from "
      << (near ? core::startsText(o.near_radius) + " starts (achiever only)" : "the world's start") << std::endl;
  for (std::size_t index : goals) {
    const core::Goal& g = all[index];
    GoalTarget target{env.renderState(g.state), g};
    // Each goal's draws from a stream of its own (the seed and the goal's place in the world):
    // --goals X runs X's trials of the whole evaluation, and learning's stream is left as it was.
    learn::GeneratorScope own((o.seed + 1) * 2654435761ULL + 11 + 1000003ULL * index);
    for (int t = 0; t < trials; ++t) {
      const core::Observation start = near ? env.resetNear(g, o.near_radius, o.seed + t) : env.reset(o.seed + t);
      rep.add(g.name, g.state.pose, reachGoal(env, agent, target, start, limits));
    }
    out << rep.goalLine(rep.goals().size() - 1) << std::flush;
  }
  out << rep.summaryLine();

  if (!out_dir.empty()) {
    fs::create_directories(out_dir);
    rep.writeJson(out_dir + "/eval.json");
    if (auto* w = dynamic_cast<sim::WorldEnv*>(&env)) {
      sim::WorldMap map = sim::renderMap(w->spec(), 1024);
      rep.drawTrajectories(map.image, [&](const core::Pose2& p) { return std::make_pair(map.px(p.x), map.py(p.y)); });
      core::savePng(map.image, out_dir + "/map.png");
    }
    std::vector<core::Image> lm = agent.landmarkImages();
    for (auto& im : lm) im = core::upscaleNearest(im, std::max(1, 64 / im.width));
    core::savePng(core::tile(lm, 16, 2), out_dir + "/landmarks.png");
    out << "  wrote " << out_dir << "/{eval.json, map.png, landmarks.png}\n";
  }
  return rep;
}

}  // namespace drs::agent

#include "dr_strategy/agent/train_achiever.hpp"

// drs_train: needs the sim's worlds for its evaluations.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "dr_strategy/agent/agent.hpp"
#include "dr_strategy/agent/episode_runner.hpp"
#include "dr_strategy/agent/learner.hpp"
#include "dr_strategy/agent/run_dir.hpp"
#include "dr_strategy/core/error.hpp"
#include "dr_strategy/core/progress.hpp"
#include "dr_strategy/core/run_dir.hpp"
#include "dr_strategy/core/stop_signals.hpp"
#include "dr_strategy/core/yaml_util.hpp"
#include "dr_strategy/learn/wm_tools.hpp"
#include "dr_strategy/core/image.hpp"
#include "dr_strategy/sim/envs.hpp"
#include "dr_strategy/sim/make_env.hpp"
#include "dr_strategy/sim/map.hpp"

namespace drs::agent {

namespace fs = std::filesystem;

namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

// A stream that drops everything (the periodic evaluations print their summary only).
struct NullStream : std::ostream {
  NullStream() : std::ostream(nullptr) {}
};

// Goal dependence: from one near start of the world's first goal, a trial towards it and one
// towards the second goal; both drawn on the world's map (first orange, second cyan, goals as
// rings of their colour) to `png`. Returns the distance between the two trials' end points.
double goalDependence(Agent& agent, core::Env& env, double radius, int steps, const std::string& png, std::ostream& out) {
  auto* world = dynamic_cast<sim::WorldEnv*>(&env);
  if (!world || env.goals().size() < 2) return NAN;
  const core::Goal& a = env.goals()[0];
  const core::Goal& b = env.goals()[1];
  GoalLimits limits;
  limits.max_steps = steps;
  limits.achiever_only = true;
  std::vector<GoalTrace> traces;
  for (const core::Goal* g : {&a, &b}) {
    const core::Observation start = env.resetNear(a, radius, 7);
    traces.push_back(reachGoal(env, agent, GoalTarget{env.renderState(g->state), *g}, start, limits));
  }
  sim::WorldMap map = sim::renderMap(world->spec(), 1024);
  const std::uint8_t colours[2][3] = {{255, 150, 0}, {0, 200, 230}};
  for (int i = 0; i < 2; ++i) {
    const auto& s = traces[i].states;
    for (size_t k = 1; k < s.size(); ++k)
      core::drawLine(map.image, map.px(s[k - 1].pose.x), map.py(s[k - 1].pose.y), map.px(s[k].pose.x), map.py(s[k].pose.y),
               colours[i], 2);
    const core::Pose2& g = (i == 0 ? a : b).state.pose;
    core::drawDisc(map.image, map.px(g.x), map.py(g.y), 7, colours[i]);
    core::drawDisc(map.image, map.px(g.x), map.py(g.y), 4, colours[1 - i]);
  }
  const core::Pose2 s0 = traces[0].states.front().pose;
  core::drawDisc(map.image, map.px(s0.x), map.py(s0.y), 5, colours[0]);
  core::savePng(map.image, png);
  const core::Pose2 ea = traces[0].states.back().pose, eb = traces[1].states.back().pose;
  const double apart = std::hypot(ea.x - eb.x, ea.y - eb.y);
  out << "goal dependence: from (" << fmt(s0.x) << ", " << fmt(s0.y) << ") towards " << a.name << " the achiever ends at ("
      << fmt(ea.x) << ", " << fmt(ea.y) << "), towards " << b.name << " at (" << fmt(eb.x) << ", " << fmt(eb.y)
      << "): " << fmt(apart) << " units apart; " << png << std::endl;
  return apart;
}

}  // namespace

int trainAchiever(const AchieverRunOptions& o, std::ostream& out) {
  if (o.wm_run.empty() || o.out.empty()) throw core::InvalidInput("train-achiever: --wm WM_RUN and --out RUN are required");
  if (o.updates < 0 || o.eval_every <= 0 || o.steps <= 0 || o.trials <= 0 || o.near_radius < 0)
    throw core::InvalidInput("train-achiever: --updates >= 0, --eval-every, --steps and --trials > 0, the near radius >= 0 (0: the world's start)");
  for (const std::string& s : o.overrides)
    if (s.rfind("agent.", 0) != 0)
      throw core::InvalidInput("train-achiever: --set " + s + ": only agent.* fields (the world model is the wm run's, frozen)");
  const core::RunDirectory wm(o.wm_run);
  if (!fs::exists(wm.checkpointPath()) || !fs::exists(wm.configPath()))
    throw core::DataError(o.wm_run + ": no checkpoint.pt and config.yaml (a drs train-wm or drs train run directory?)");
  std::string data = o.data;
  if (data.empty()) {
    learn::TrainWmData d;
    if (!learn::readTrainWmData(o.wm_run, &d))
      throw core::DataError(o.wm_run + "/train_wm.yaml missing: give the replay with --data DIR");
    data = d.data_dir;
  }

  const core::RunDirectory run_dir(o.out);
  run_dir.create();
  run_dir.removeTemps(out);
  const bool resume = run_dir.resumable();
  // The wm run's config may predate an agent field: storedConfigs fills in its default.
  // From the world's start the achiever drives alone too: this agent has no trained landmarks.
  // (Over a route graph the graph stands in for the highway.)
  auto configs = storedConfigs(resume ? run_dir.configPath() : wm.configPath(), o.overrides);
  learn::RunConfig& run = configs.first;
  AgentConfig& cfg = configs.second;
  if (o.near_radius == 0 && cfg.route.mode != "graph") cfg.strategy.strategic_achieve = false;
  if (o.threads > 0) run.threads = o.threads;
  if (!resume) run.seed = o.seed;
  core::ReplayBuffer replay = learn::loadReplayData(run, data, out);

  Agent agent(run, cfg);
  core::RunState st;
  st.world = o.world;
  st.kind = "achiever";
  st.seed = o.seed;
  if (resume) {
    st = run_dir.resumeCheck(st);  // the same world and seed, or a refusal naming both
    agent.load(run_dir.checkpointPath());
    out << "resuming " << o.out << " at update " << agent.updates() << std::endl;
  } else {
    agent.loadWorldModel(wm.checkpointPath());
    out << "world model of " << o.wm_run << " (frozen)" << std::endl;
  }
  run_dir.writeConfig(agent.configText());
  agent.buildRoutes(replay, out);  // agent.route.mode graph: the frozen model's graph of this replay

  sim::EnvOptions eo;
  eo.image_size = agent.imageSize();
  auto env = sim::makeEnv(o.world, eo);
  EvalOptions eval;
  eval.trials = o.trials;
  eval.seed = 1000;  // the same starts at every evaluation, apart from the agent's seed
  eval.near_radius = o.near_radius;
  eval.max_steps = o.steps;
  std::string starts = core::startsText(o.near_radius);
  std::replace(starts.begin(), starts.end(), ':', '_');

  std::ofstream log(o.out + "/achiever.jsonl", std::ios::app);
  NullStream quiet;
  Metrics last;
  auto evaluateNow = [&](bool final) {
    core::EvalReport r = evaluate(agent, *env, eval, final ? o.out + "/eval_" + starts : "", final ? out : quiet);
    nlohmann::ordered_json j;
    j["updates"] = agent.updates();
    j["wall_s"] = st.seconds;
    j["starts"] = r.starts();
    j["steps"] = o.steps;
    j["success_rate"] = r.successRate();
    j["within"] = r.withinShares();
    j["mean_closest"] = r.meanClosest();
    for (const char* k : {"achiever/return", "achiever/progress", "achiever/replay_progress", "achiever/std",
                          "achiever/saturated", "achiever/bc_nll", "achiever/distill_nll", "achiever/distill_cost",
                          "achiever/distill_own_cost", "achiever/distill_shift",
                          "achiever/td_own", "achiever/td_goal",
                          "temporal_distance/loss"})
      if (last.count(k) && std::isfinite(last[k])) j[k] = last[k];
    log << j.dump() << "\n";
    log.flush();
    if (!final)
      out << "eval at update " << agent.updates() << " (" << fmt(st.seconds / 60) << " min of learning):"
          << r.summaryLine().substr(1) << std::flush;
  };
  auto checkpoint = [&] {
    st.updates = agent.updates();
    run_dir.commit(st, nullptr, [&](const std::string& path) { agent.save(path); });
  };

  if (agent.updates() == 0 && o.updates > 0) evaluateNow(false);  // --updates 0: the final one only
  core::StopSignals signals;
  using Clock = std::chrono::steady_clock;
  const std::int64_t start_updates = agent.updates();
  core::Progress progress("train-achiever", static_cast<std::uint64_t>(std::max<std::int64_t>(0, o.updates - start_updates)),
                    out, 10.0);
  while (agent.updates() < o.updates) {
    if (core::StopSignals::requested()) {
      checkpoint();
      out << core::StopSignals::name() << ": checkpoint at update " << agent.updates() << std::endl;
      return core::StopSignals::exitCode();
    }
    const auto t0 = Clock::now();
    last = agent.update(replay, UpdateScope::Achiever);
    st.seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    std::ostringstream x;
    x << "ach ret " << fmt(last["achiever/return"]) << " progress " << fmt(last["achiever/progress"])
      << " replay progress " << fmt(last.count("achiever/replay_progress") ? last["achiever/replay_progress"] : NAN)
      << " std " << fmt(last["achiever/std"]) << " saturated " << fmt(last["achiever/saturated"])
      << " td " << fmt(last["temporal_distance/loss"]);
    if (last.count("achiever/bc_nll")) x << " bc nll " << fmt(last["achiever/bc_nll"]);
    if (last.count("achiever/distill_nll"))
      x << " distill nll " << fmt(last["achiever/distill_nll"]) << " plan cost " << fmt(last["achiever/distill_cost"])
        << " own cost " << fmt(last["achiever/distill_own_cost"]) << " shift " << fmt(last["achiever/distill_shift"]);
    if (last.count("achiever/td_own")) x << " td own/goal " << fmt(last["achiever/td_own"]) << "/" << fmt(last["achiever/td_goal"]);
    progress.update(static_cast<std::uint64_t>(agent.updates() - start_updates), x.str());
    if (agent.updates() % o.eval_every == 0 && agent.updates() < o.updates) {
      evaluateNow(false);
      checkpoint();
    }
  }
  checkpoint();
  evaluateNow(true);
  if (o.near_radius > 0) goalDependence(agent, *env, o.near_radius, o.steps, o.out + "/goal_dependence.png", out);
  out << "wrote " << o.out << "/{checkpoint.pt, achiever.jsonl, eval_" << starts << "/"
      << (o.near_radius > 0 ? ", goal_dependence.png}" : "}") << std::endl;
  return 0;
}

}  // namespace drs::agent

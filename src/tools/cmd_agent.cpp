// drs train / eval / train-achiever / config / bench agent: the agent's training loop, evaluation, the
// config a run uses and the update benchmark.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <random>
#include <sstream>

#include "args.hpp"
#include "commands.hpp"
#include "dr_strategy/agent/agent.hpp"
#include "dr_strategy/agent/learner.hpp"
#include "dr_strategy/agent/run_dir.hpp"
#include "dr_strategy/agent/train_achiever.hpp"
#include "dr_strategy/core/error.hpp"
#include "dr_strategy/core/stop_signals.hpp"
#include "dr_strategy/core/yaml_path.hpp"
#include "dr_strategy/sim/make_env.hpp"

namespace drs::tool {

int cmdTrain(const std::vector<std::string>& argv) {
  const tool::Args a(argv, {"world", "preset", "agent", "frames", "seed", "out", "threads", "set"}, {"no-eval"});
  agent::TrainOptions o;
  o.world = a.str("world", o.world);
  o.preset = a.str("preset", o.preset);
  o.kind = a.str("agent", o.kind);
  o.frames = static_cast<std::uint64_t>(a.integer("frames", static_cast<long long>(o.frames)));
  o.seed = static_cast<std::uint64_t>(a.integer("seed", 0));
  o.out = a.str("out");
  o.threads = static_cast<int>(a.integer("threads", 0));
  o.overrides = a.list("set");
  o.final_eval = !a.flag("no-eval");
  // SIGINT / SIGTERM: the loop stops after the current step, checkpoints and exits 128 + signal.
  core::StopSignals signals;
  agent::TrainHooks hooks;
  hooks.stop = [told = false]() mutable {
    if (!core::StopSignals::requested()) return false;
    if (!told) std::cout << core::StopSignals::name() << ": saving a checkpoint before exiting (again: exit now)" << std::endl;
    told = true;
    return true;
  };
  hooks.stopped_exit_code = [] { return core::StopSignals::requested() ? core::StopSignals::exitCode() : 0; };
  return agent::train(o, std::cout, hooks);
}

int cmdEval(const std::vector<std::string>& argv) {
  const tool::Args a(argv, {"run", "world", "trials", "out", "threads", "seed", "starts", "steps", "goals", "set"});
  agent::EvalOptions eval;
  for (std::stringstream names(a.str("goals", "")); names.good();) {
    std::string name;
    std::getline(names, name, ',');
    if (!name.empty()) eval.goals.push_back(name);
  }
  eval.trials = static_cast<int>(a.integer("trials", 0));
  eval.seed = static_cast<std::uint64_t>(a.integer("seed", 0));
  eval.near_radius = core::parseStarts(a.str("starts", "world"));
  eval.max_steps = static_cast<int>(a.integer("steps", 0));
  if (eval.max_steps < 0) a.fail("--steps must be >= 0 (0: the world's limit)");
  const std::string run = a.str("run");
  auto ag = agent::loadRun(run, static_cast<int>(a.integer("threads", 0)), a.list("set"), &std::cout);
  std::string world = a.str("world", "");
  if (world.empty()) {
    core::YamlField st = core::YamlField::loadFile(run + "/state.yaml");
    world = st["world"].as<std::string>();
  }
  sim::EnvOptions eo;
  eo.image_size = ag->imageSize();
  auto env = sim::makeEnv(world, eo);
  std::string starts = core::startsText(eval.near_radius);  // eval/ or eval_near_3/
  std::replace(starts.begin(), starts.end(), ':', '_');
  const std::string dflt = run + (eval.near_radius > 0 ? "/eval_" + starts : "/eval");
  agent::EvalReport r = agent::evaluate(*ag, *env, eval, a.str("out", dflt), std::cout);
  std::cout << "success_rate=" << r.successRate() << std::endl;
  return 0;
}

int cmdTrainAchiever(const std::vector<std::string>& argv) {
  const tool::Args a(argv, {"wm", "out", "data", "world", "updates", "eval-every", "starts", "steps", "trials", "seed", "threads", "set"});
  agent::AchieverRunOptions o;
  o.wm_run = a.str("wm");
  o.out = a.str("out");
  o.data = a.str("data", "");
  o.world = a.str("world", o.world);
  o.updates = static_cast<int>(a.integer("updates", o.updates));
  o.eval_every = static_cast<int>(a.integer("eval-every", o.eval_every));
  o.near_radius = core::parseStarts(a.str("starts", "near:3"));
  o.steps = static_cast<int>(a.integer("steps", o.steps));
  o.trials = static_cast<int>(a.integer("trials", o.trials));
  o.seed = static_cast<std::uint64_t>(a.integer("seed", 0));
  o.threads = static_cast<int>(a.integer("threads", 0));
  o.overrides = a.list("set");
  return agent::trainAchiever(o, std::cout);
}

int cmdConfig(const std::vector<std::string>& argv) {
  const tool::Args a(argv, {"run", "preset", "set", "sets", "get"});
  if (!a.has("run") && !a.has("preset")) a.fail("give --run RUN, --preset P or both");
  std::vector<std::string> overrides = a.list("set");
  std::istringstream words(a.str("sets", ""));  // the launch files' `set`, as the nodes' ~set
  for (std::string w; words >> w;) overrides.push_back(w);
  std::pair<learn::RunConfig, agent::AgentConfig> c;
  if (!a.has("preset")) {
    const core::RunDirectory files(a.str("run"));
    if (!std::filesystem::exists(files.configPath()))
      throw core::DataError(a.str("run") + ": no config.yaml (not a run directory?)");
    c = agent::storedConfigs(files.configPath(), overrides);
  } else {
    agent::RunSpec spec;
    spec.preset = a.str("preset");
    spec.overrides = overrides;
    c = agent::runDirConfigs(a.str("run", ""), spec);
  }
  // The config as the run saves it (its config.yaml).
  YAML::Node n = agent::savedConfig(c.first, c.second);
  if (a.has("get")) {
    n = core::findPath(n, core::splitDotted(a.str("get")));
    if (!n.IsDefined()) a.fail("--get " + a.str("get") + ": no such field");
  }
  if (n.IsScalar()) {
    std::cout << n.as<std::string>() << "\n";
  } else {
    YAML::Emitter e;
    e << n;
    std::cout << e.c_str() << "\n";
  }
  return 0;
}

int cmdBenchAgent(const std::vector<std::string>& argv) {
  const tool::Args a(argv, {"preset", "updates", "warmup", "threads", "set", "action-dim", "trace"});
  auto [run, cfg] = agent::presetConfigs(a.str("preset", "cpu"), a.list("set"));
  run.threads = static_cast<int>(a.integer("threads", 2));
  run.world_model.action_dim = static_cast<int>(a.integer("action-dim", 2));
  agent::Agent ag(run, cfg);
  // Synthetic replay: smooth random frames so the model sees structure, random actions.
  core::ReplayConfig rc;
  rc.image_size = run.world_model.image_size;
  rc.action_dim = run.world_model.action_dim;
  rc.capacity = 4096;
  rc.chunk = 1024;
  core::ReplayBuffer replay(rc);
  std::mt19937_64 rng(0);
  std::uniform_int_distribution<int> px(0, 255);
  std::uniform_real_distribution<float> act(-1, 1);
  core::Image img(rc.image_size, rc.image_size);
  std::vector<float> action(rc.action_dim);
  for (int i = 0; i < 2048; ++i) {
    for (auto& b : img.data) b = static_cast<std::uint8_t>(px(rng));
    for (auto& v : action) v = act(rng);
    replay.add(img, action, i % 500 == 0, false);
  }
  const int warmup = static_cast<int>(a.integer("warmup", 2)), n = static_cast<int>(a.integer("updates", 10));
  for (int i = 0; i < warmup; ++i) ag.update(replay);
  if (a.has("trace")) ag.traceNextUpdate(a.str("trace"));
  std::vector<double> times;
  double side_by_side = 0;
  std::map<std::string, std::vector<double>> phases;
  for (int i = 0; i < n; ++i) {
    auto t0 = std::chrono::steady_clock::now();
    agent::Metrics m = ag.update(replay);
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    std::cout << "update " << i << ": " << times.back() << " s" << std::endl;
    for (const auto& [k, v] : m)
      if (k.rfind("time/", 0) == 0) phases[k.substr(5)].push_back(v);
    side_by_side = m["policies/side_by_side"];
  }
  for (auto& [k, v] : phases) {
    std::sort(v.begin(), v.end());
    std::cout << "phase " << k << ": " << v[v.size() / 2] << " s (median)" << std::endl;
  }
  std::sort(times.begin(), times.end());
  std::cout << "preset=" << run.name << " threads=" << run.threads << " batch=" << run.world_model.batch << "x"
            << run.world_model.length << " image=" << run.world_model.image_size
            << " policies_side_by_side=" << side_by_side << "\n";
  std::cout << "s_per_update=" << times[times.size() / 2] << std::endl;
  return 0;
}

}  // namespace drs::tool

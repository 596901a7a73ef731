// bench_reach: control rate of goal reaching (agent act + simulator step) and the policy's
// per-step latency, in-process (makeEnv) and through the ROS simulator (RosEnv: ~step service),
// on an untrained agent of a preset (the cost of a step does not depend on the weights).
//
//   bench_reach --preset cpu --world four_rooms --steps 2000 --threads 1 [--set a.b=v]... [--ros] [--make-run DIR]
//
// --ros needs a running simulator (rosrun dr_strategy simulator _image_size:=<preset's>).
// --make-run DIR writes config.yaml + checkpoint.pt of the untrained agent (for serve mode) and exits.
// --service times the running dr_strategy node's reach_goal_image service instead (full path:
// client -> node -> act + ~step per step), --steps per call, 3 calls; prints service_steps_per_s.
// --trace F writes a chrome trace (torch's autograd profiler) of the in-process goal steps.
// Last line: steps_per_s=<in-process> [ros_steps_per_s=<through ~step>].
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <ros/ros.h>
#include <torch/csrc/autograd/profiler_legacy.h>

#include "dr_strategy/EvalGoals.h"
#include "dr_strategy/ReachGoalImage.h"
#include "dr_strategy/agent/agent.hpp"
#include "dr_strategy/agent/episode_runner.hpp"
#include "dr_strategy/agent/train_loop.hpp"
#include "dr_strategy/core/atomic_file.hpp"
#include "dr_strategy/core/process.hpp"
#include "dr_strategy/node/ros_env.hpp"
#include "dr_strategy/sim/make_env.hpp"

namespace {

using Clock = std::chrono::steady_clock;
double secs(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

struct Result {
  double steps_per_s, act_ms_median, act_ms_p99, env_ms_median;
};

// `steps` steps of goal reaching in windows of 500 (each a reachGoal, so that the highway/achiever
// switch happens in each); the trace times the agent's acts and the env's steps.
Result runGoal(drs::agent::Agent& ag, drs::core::Env& env, const drs::core::Image& goal, int steps) {
  drs::core::Observation obs = env.reset(0);
  std::vector<double> act, stp;
  auto t0 = Clock::now();
  for (int done = 0; done < steps;) {
    drs::agent::GoalLimits lim;
    lim.max_steps = std::min(500, steps - done);
    drs::agent::GoalTrace tr = drs::agent::reachGoal(env, ag, drs::agent::GoalTarget{goal, std::nullopt}, obs, lim,
                                                     [&](const drs::agent::GoalStep& s) {
                                                       obs = s.obs;
                                                       return true;
                                                     });
    for (double s : tr.act_seconds) act.push_back(s * 1e3);
    for (double s : tr.step_seconds) stp.push_back(s * 1e3);
    done += tr.steps;
  }
  const double total = secs(t0, Clock::now());
  std::sort(act.begin(), act.end());
  std::sort(stp.begin(), stp.end());
  return {steps / total, act[act.size() / 2], act[act.size() * 99 / 100], stp[stp.size() / 2]};
}

}  // namespace

int main(int argc, char** argv) {
  drs::core::preferPassiveOpenMp(argv);
  std::string preset = "cpu", world = "four_rooms", make_run, trace;
  std::vector<std::string> sets;
  int steps = 2000, threads = 1;
  bool use_ros = false, service = false;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto next = [&] { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
    if (a == "--preset") preset = next();
    else if (a == "--world") world = next();
    else if (a == "--steps") steps = std::atoi(next().c_str());
    else if (a == "--threads") threads = std::atoi(next().c_str());
    else if (a == "--ros") use_ros = true;
    else if (a == "--service") service = true;
    else if (a == "--make-run") make_run = next();
    else if (a == "--set") sets.push_back(next());
    else if (a == "--trace") trace = next();
    else if (a.rfind("__", 0) == 0 || a.find(":=") != std::string::npos) continue;
    else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  try {
    if (service) {
      ros::init(argc, argv, "bench_reach", ros::init_options::AnonymousName);
      ros::NodeHandle nh;
      dr_strategy::EvalGoals eg;
      if (!ros::service::waitForService("/simulator/eval_goals", ros::Duration(30)) ||
          !ros::service::call("/simulator/eval_goals", eg) || eg.response.goals.empty())
        throw std::runtime_error("no simulator");
      ros::service::waitForService("/reach_goal_image", ros::Duration(60));
      std::vector<double> rates;
      for (int k = 0; k < 4; ++k) {
        dr_strategy::ReachGoalImage r;
        r.request.goal = eg.response.goals.back().image;
        r.request.max_steps = k == 0 ? 50 : steps;
        r.request.reach_distance = -1;
        auto t0 = Clock::now();
        if (!ros::service::call("/reach_goal_image", r) || !r.response.success)
          throw std::runtime_error("reach_goal_image failed: " + r.response.message);
        if (k > 0) rates.push_back(r.response.steps / secs(t0, Clock::now()));
      }
      std::sort(rates.begin(), rates.end());
      std::printf("reach_goal_image service: %.1f steps/s (median of 3 calls of %d steps)\n", rates[1], steps);
      std::printf("service_steps_per_s=%f\n", rates[1]);
      return 0;
    }
    drs::agent::TrainOptions o;
    o.preset = preset;
    o.overrides = sets;
    auto [run, cfg] = drs::agent::runConfigs(o);
    run.threads = threads;
    drs::sim::EnvOptions eo;
    eo.image_size = run.world_model.image_size;
    auto env = drs::sim::makeEnv(world, eo);
    run.world_model.action_dim = env->actionDim();
    drs::agent::Agent ag(run, cfg);
    if (!make_run.empty()) {
      std::filesystem::create_directories(make_run);
      drs::core::atomicWriteText(make_run + "/config.yaml", ag.configText());
      ag.save(make_run + "/checkpoint.pt");
      std::printf("wrote an untrained %s agent for %s to %s\n", preset.c_str(), world.c_str(), make_run.c_str());
      return 0;
    }
    const drs::core::Image goal = env->renderState(env->goals().back().state);
    runGoal(ag, *env, goal, 50);  // warm-up
    if (!trace.empty()) {
      torch::autograd::profiler::RecordProfile guard(trace);
      runGoal(ag, *env, goal, steps);
    }
    Result r = runGoal(ag, *env, goal, steps);
    std::printf("preset=%s world=%s image=%d threads=%d steps=%d\n", preset.c_str(), world.c_str(),
                run.world_model.image_size, threads, steps);
    std::printf("in-process: %.1f steps/s, act median %.3f ms (p99 %.3f), env step median %.3f ms\n", r.steps_per_s,
                r.act_ms_median, r.act_ms_p99, r.env_ms_median);
    std::string last = "steps_per_s=" + std::to_string(r.steps_per_s);
    if (use_ros) {
      ros::init(argc, argv, "bench_reach", ros::init_options::AnonymousName);
      ros::NodeHandle nh;
      drs::node::RosEnvParams ep;
      ep.image_size = run.world_model.image_size;
      drs::node::RosEnv renv(nh, ep);
      runGoal(ag, renv, goal, 50);
      Result q = runGoal(ag, renv, goal, steps);
      std::printf("through ROS ~step: %.1f steps/s, act median %.3f ms, ~step call median %.3f ms (in-process step %.3f ms)\n",
                  q.steps_per_s, q.act_ms_median, q.env_ms_median, r.env_ms_median);
      last += " ros_steps_per_s=" + std::to_string(q.steps_per_s);
    }
    std::printf("%s\n", last.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_reach: %s\n", e.what());
    return 1;
  }
  return 0;
}

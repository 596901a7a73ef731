#include "dr_strategy/agent/learner.hpp"

// drs_train: train() over the sim's worlds and the evaluation with map PNGs. The loop itself is
// trainOnEnv in train_loop.cpp (drs_agent).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "dr_strategy/core/error.hpp"
#include "dr_strategy/core/image.hpp"
#include "dr_strategy/sim/envs.hpp"
#include "dr_strategy/sim/make_env.hpp"
#include "dr_strategy/sim/map.hpp"

namespace drs::agent {

namespace fs = std::filesystem;

namespace {

void writeAtomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::trunc);
    if (!f) throw DataError(tmp + ": cannot write");
    f << text;
    f.flush();
    if (!f) throw DataError(tmp + ": write failed");
  }
  fs::rename(tmp, path);
}

}  // namespace

int train(const TrainOptions& o, std::ostream& out) {
  if (o.out.empty()) throw InvalidInput("train: --out RUN is required");
  const auto [run, cfg] = runConfigs(o);
  EnvOptions eo;
  eo.image_size = run.world_model.image_size;
  std::unique_ptr<Env> env = makeEnv(o.world, eo);
  const int trials = cfg.train.eval_trials;
  TrainHooks hooks;
  hooks.evaluate = [&](Agent& agent, const std::string& dir) {
    auto eval_env = makeEnv(o.world, eo);
    return evaluate(agent, *eval_env, trials, dir, out, o.seed);
  };
  return trainOnEnv(o, *env, out, hooks);
}

EvalReport evaluate(Agent& agent, Env& env, int trials, const std::string& out_dir, std::ostream& out,
                    std::uint64_t seed) {
  if (trials <= 0) trials = env.goalTrials();
  EvalReport rep;
  rep.world = env.name();
  struct Track {
    std::vector<Pose2> poses;
    std::vector<Phase> phases;
    bool success = false;
  };
  std::vector<Track> tracks;
  int total = 0, wins = 0;
  out << "evaluating " << env.goals().size() << " goals x " << trials << " trials, " << env.goalStepLimit()
      << " steps each" << std::endl;
  for (size_t gi = 0; gi < env.goals().size(); ++gi) {
    const Goal& g = env.goals()[gi];
    Image goal_img = env.renderState(g.state);
    GoalResult gr;
    gr.name = g.name;
    double steps_sum = 0, closest_sum = 0;
    int arrivals = 0;
    for (int t = 0; t < trials; ++t) {
      Observation obs = env.reset(seed + t);
      agent.beginGoal(goal_img);
      Track tr;
      tr.poses.push_back(obs.state.pose);
      tr.phases.push_back(agent.info().phase);
      bool first = true;
      int steps = 0;
      for (; steps < env.goalStepLimit(); ++steps) {
        auto a = agent.act(obs.image, first, /*sample=*/false);
        first = false;
        obs = env.step(a);
        tr.poses.push_back(obs.state.pose);
        tr.phases.push_back(agent.info().phase);
        if (env.success(g, obs.state)) {
          tr.success = true;
          ++steps;
          break;
        }
      }
      arrivals += agent.info().highway_arrived;
      double closest = 1e300;
      for (const Pose2& p : tr.poses)
        closest = std::min(closest, std::abs(p.x - g.state.pose.x) + std::abs(p.y - g.state.pose.y));
      closest_sum += closest;
      gr.trials++;
      if (tr.success) {
        gr.successes++;
        steps_sum += steps;
      }
      tracks.push_back(std::move(tr));
    }
    gr.mean_steps = gr.successes ? steps_sum / gr.successes : 0;
    gr.highway_arrivals = static_cast<double>(arrivals) / trials;
    gr.mean_closest = closest_sum / trials;
    rep.mean_closest += gr.mean_closest / env.goals().size();
    total += gr.trials;
    wins += gr.successes;
    rep.goals.push_back(gr);
    char line[200];
    std::snprintf(line, sizeof line, "  %-16s %d/%d  mean steps %6.1f  highway arrived %3.0f%%  closest %6.2f\n",
                  gr.name.c_str(), gr.successes, gr.trials, gr.mean_steps, 100 * gr.highway_arrivals, gr.mean_closest);
    out << line << std::flush;
  }
  rep.success_rate = total ? static_cast<double>(wins) / total : 0;
  char line[120];
  std::snprintf(line, sizeof line, "  success rate %.1f%% (%d/%d), mean closest approach %.2f\n", 100 * rep.success_rate,
                wins, total, rep.mean_closest);
  out << line;

  if (!out_dir.empty()) {
    fs::create_directories(out_dir);
    std::ostringstream j;
    j << "{\n  \"world\": \"" << rep.world << "\",\n  \"success_rate\": " << rep.success_rate
      << ",\n  \"mean_closest\": " << rep.mean_closest << ",\n  \"goals\": [\n";
    for (size_t i = 0; i < rep.goals.size(); ++i) {
      const auto& g = rep.goals[i];
      j << "    {\"name\": \"" << g.name << "\", \"trials\": " << g.trials << ", \"successes\": " << g.successes
        << ", \"mean_steps\": " << g.mean_steps << ", \"highway_arrivals\": " << g.highway_arrivals << ", \"mean_closest\": " << g.mean_closest << "}"
        << (i + 1 < rep.goals.size() ? "," : "") << "\n";
    }
    j << "  ]\n}\n";
    writeAtomic(out_dir + "/eval.json", j.str());
    if (auto* w = dynamic_cast<WorldEnv*>(&env)) {
      WorldMap map = renderMap(w->spec(), 1024);
      const std::uint8_t hw[3] = {40, 120, 255}, ach[3] = {255, 150, 0}, ex[3] = {200, 200, 200};
      const std::uint8_t ok[3] = {0, 230, 0}, bad[3] = {230, 0, 0};
      for (const Track& tr : tracks) {
        for (size_t k = 1; k < tr.poses.size(); ++k) {
          const std::uint8_t* c = tr.phases[k] == Phase::Highway ? hw : tr.phases[k] == Phase::Achiever ? ach : ex;
          drawLine(map.image, map.px(tr.poses[k - 1].x), map.py(tr.poses[k - 1].y), map.px(tr.poses[k].x),
                   map.py(tr.poses[k].y), c, 2);
        }
        drawDisc(map.image, map.px(tr.poses.back().x), map.py(tr.poses.back().y), 5, tr.success ? ok : bad);
      }
      savePng(map.image, out_dir + "/map.png");
    }
    std::vector<Image> lm = agent.landmarkImages();
    for (auto& im : lm) im = upscaleNearest(im, std::max(1, 64 / im.width));
    savePng(tile(lm, 16, 2), out_dir + "/landmarks.png");
    out << "  wrote " << out_dir << "/{eval.json, map.png, landmarks.png}\n";
  }
  return rep;
}

}  // namespace drs::agent

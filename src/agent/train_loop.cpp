#include "dr_strategy/agent/train_loop.hpp"

// The environment-agnostic training loop (drs_agent: no sim), shared by `drs train` (over an
// in-process world) and the dr_strategy node's train mode (over the ROS simulator).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <random>
#include <sstream>

#include "dr_strategy/agent/episode_runner.hpp"
#include "dr_strategy/agent/landmark_poses.hpp"
#include "dr_strategy/agent/run_dir.hpp"
#include "dr_strategy/core/curves.hpp"
#include "dr_strategy/core/error.hpp"
#include "dr_strategy/core/image.hpp"
#include "dr_strategy/core/progress.hpp"
#include "dr_strategy/core/replay.hpp"

namespace drs::agent {

namespace fs = std::filesystem;

namespace {

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

RunSpec specOf(const TrainOptions& o) { return RunSpec{o.preset, o.kind, o.seed, o.overrides}; }

// Redraws RUN/curves.png from the run's logs. A picture that cannot be drawn must not end a
// run: it is reported and training goes on.
void drawRunCurves(const std::string& run, std::ostream& out) {
  try {
    core::writeCurves({core::loadCurves(run)}, core::RunDirectory(run).curvesPath());
  } catch (const std::exception& e) {
    out << "warning: curves.png not written: " << e.what() << std::endl;
  }
}

// An evaluation joins RUN/evals.jsonl (frames, wall time, success at every radius, closest
// approach, highway arrival) and the curves.
void recordEval(const std::string& run, std::uint64_t frames, double wall_s, const core::EvalReport& r, std::ostream& out) {
  core::appendEvalPoint(run, static_cast<double>(frames), wall_s, r);
  drawRunCurves(run, out);
}


// The share of the last 1,000 acting steps whose image did not change (core::sameImage): a policy
// pinned to a wall shows here long before it shows in the returns.
class StillShare {
 public:
  void add(bool still) {
    window_.push_back(still);
    count_ += still;
    if (window_.size() > 1000) {
      count_ -= window_.front();
      window_.pop_front();
    }
  }
  double share() const { return window_.empty() ? 0.0 : static_cast<double>(count_) / window_.size(); }

 private:
  std::deque<bool> window_;
  std::size_t count_ = 0;
};
}  // namespace

Metrics replayFidelity(Agent& agent, const core::ReplayBuffer& replay) {
  if (replay.size() < 1000) return {};
  const std::uint64_t held_n = std::min<std::uint64_t>(2000, replay.size() / 10);
  learn::FidelitySpec spec;
  spec.horizons = {1, 5, 15};
  spec.sequences = 32;
  // The spec's default probe, k-NN over 80,000 latents: cheap enough for every few thousand frames.
  spec.strip_sequences = 0;
  learn::FidelityResult r;
  try {
    r = agent.fidelity({&replay, replay.begin(), replay.end() - held_n}, {&replay, replay.end() - held_n, replay.end()},
                       spec);
  } catch (const core::InvalidInput&) {
    return {};  // no window without an episode start among the newest steps
  }
  Metrics m;
  learn::addFidelityMetrics(r, spec.horizons, m);
  return m;
}

std::pair<learn::RunConfig, AgentConfig> runConfigs(const TrainOptions& o) {
  return runDirConfigs(o.out, specOf(o));
}

int trainOnEnv(const TrainOptions& o, core::Env& env_ref, std::ostream& out, const TrainHooks& hooks) {
  if (o.out.empty()) throw core::InvalidInput("train: --out RUN is required");
  RunDir dir(o.out, out);
  auto [run, cfg] = dir.configs(specOf(o));
  if (o.threads > 0) run.threads = o.threads;

  core::Env* env = &env_ref;
  if (env->imageSize() != run.world_model.image_size)
    throw core::ConfigError(o.out, "the env serves " + std::to_string(env->imageSize()) + "px images but the model expects " +
                                 std::to_string(run.world_model.image_size) + "px (world_model.image_size)");
  run.world_model.action_dim = env->actionDim();

  Agent agent(run, cfg);
  core::ReplayConfig rc;
  rc.capacity = run.replay.capacity;
  rc.image_size = run.world_model.image_size;
  rc.action_dim = env->actionDim();
  rc.chunk = run.replay.chunk;
  rc.state_dim = static_cast<int>(core::stateVector(env->state()).size());
  core::ReplayBuffer replay(rc);
  core::RunState identity;
  identity.world = o.world;
  identity.kind = o.kind;
  identity.seed = o.seed;
  const bool resumed = dir.resuming();
  // An actor keeps no replay (its learner does) and never updates.
  core::ReplayBuffer* kept = o.learn ? &replay : nullptr;
  core::RunState st = dir.start(&identity, agent, kept, out);

  out << (o.learn ? "training " : "acting (learning off) as ") << o.kind << " on " << env->name() << " for "
      << o.frames << " frames (preset " << run.name << ", " << run.world_model.image_size << "px, " << run.threads << " threads, seed " << o.seed
      << "); run directory " << o.out << std::endl;
  std::mt19937_64 rng(o.seed * 104729 + 3);
  std::uniform_real_distribution<float> uni(-1.0f, 1.0f);
  std::vector<float> action(env->actionDim()), zeros(env->actionDim(), 0.0f);
  core::Observation obs = env->reset(o.seed);
  if (kept) kept->add(obs.image, zeros, true, false, core::stateVector(obs.state));
  if (hooks.on_step) hooks.on_step(agent, TrainStep{obs, zeros, st.frames, false, nullptr});
  agent.beginExplore();
  std::ofstream metrics(dir.files().metricsPath(), std::ios::app);
  const std::uint64_t start_frames = st.frames;
  core::Progress progress("train", o.frames, out, 10.0, start_frames);
  Metrics last;
  // Wall time of the run: this process's time in the loop on top of what earlier ones spent.
  const auto t_start = std::chrono::steady_clock::now();
  const double seconds_before = st.seconds;
  auto wallSeconds = [&] {
    return seconds_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  };
  std::uint64_t next_fidelity =
      cfg.train.fidelity_every > 0 ? (st.frames / cfg.train.fidelity_every + 1) * cfg.train.fidelity_every : ~0ull;
  std::uint64_t next_ckpt = st.frames + cfg.train.checkpoint_every;
  // agent.route.explore: exploring drives over a route graph, rebuilt from the growing replay.
  const std::uint64_t routes_every =
      cfg.route.mode == "graph" && cfg.route.explore ? static_cast<std::uint64_t>(cfg.route.rebuild_every) : 0;
  std::uint64_t next_routes = 0;
  // Goal evaluations after every eval_every frames of acting: at seed_frames + k * eval_every
  // (k >= 1), the same frames whether or not the run was resumed in between.
  const std::uint64_t seed_end = static_cast<std::uint64_t>(cfg.train.seed_frames);
  const std::uint64_t eval_every = static_cast<std::uint64_t>(cfg.train.eval_every);
  auto evalAfter = [&](std::uint64_t frames) {
    return frames < seed_end ? seed_end + eval_every : seed_end + ((frames - seed_end) / eval_every + 1) * eval_every;
  };
  std::uint64_t next_eval = eval_every > 0 ? evalAfter(st.frames) : ~0ull;
  HighwayArrivals highway;
  StillShare still;
  // Where the landmarks lie (mean pose of the states nearest each), kept beside the checkpoint
  // for displays (the serving node's rviz view); continued on resume.
  const std::string places_path = RunDir::landmarkPosesPath(o.out);
  LandmarkPoses places(agent.numLandmarks());
  if (resumed && fs::exists(places_path)) {
    LandmarkPoses stored = LandmarkPoses::load(places_path);
    if (stored.size() == agent.numLandmarks()) places = stored;
  }
  const std::string ckpt = dir.files().checkpointPath();
  auto checkpoint = [&] {
    st.seconds = wallSeconds();
    places.save(places_path);
    dir.checkpoint(agent, kept, st);
    if (hooks.on_checkpoint) hooks.on_checkpoint(ckpt);
  };

  bool stopped = false, session_start = true;
  while (st.frames < o.frames) {
    if (hooks.stop && hooks.stop()) {
      stopped = true;
      break;
    }
    if (hooks.on_episode_start && (session_start || obs.is_first)) hooks.on_episode_start(agent);
    session_start = false;
    const bool acting = st.frames >= static_cast<std::uint64_t>(cfg.train.seed_frames);
    core::Image before;
    if (acting) {
      action = agent.act(obs.image, obs.is_first, true, obs.state.pose.yaw);
      highway.observe(agent.info());
      before = obs.image;
    } else if (obs.is_first || st.frames % cfg.train.seed_repeat == 0) {  // held for seed_repeat steps
      for (auto& a : action) a = uni(rng);
    }
    obs = env->step(action);
    ++st.frames;
    if (acting) {
      places.add(agent.currentLandmark(), obs.state.pose);
      still.add(!obs.is_first && core::sameImage(obs.image, before));
    }
    const std::vector<float>& stored = obs.is_first ? zeros : action;
    if (kept) kept->add(obs.image, stored, obs.is_first, obs.is_last, core::stateVector(obs.state));
    const bool updated = kept && acting && st.frames % cfg.train.train_every == 0;
    if (updated) last = agent.update(replay);
    if (updated && routes_every > 0 && st.frames >= next_routes) {  // agent.route.explore
      out << "frame " << st.frames << ": ";
      agent.buildRoutes(replay, out);
      next_routes = st.frames + routes_every;
    }
    if (hooks.on_step) hooks.on_step(agent, TrainStep{obs, stored, st.frames, acting, updated ? &last : nullptr});
    if (st.frames == static_cast<std::uint64_t>(cfg.train.seed_frames) && st.frames > start_frames)
      out << "seed frames done (" << st.frames << "); " << (o.learn ? "learning" : "acting") << " starts" << std::endl;

    if (!o.learn && st.frames % 100 == 0)
      progress.update(st.frames, "acting, model of " + std::to_string(agent.updates()) + " updates | arrive " +
                                     std::to_string(highway.arrivals) + "/" + std::to_string(highway.picks) +
                                     " still " + std::to_string(std::lround(100 * still.share())) + "%" + " phase " + (acting ? core::phaseName(agent.info().phase) : "seed (random)"));
    if (st.frames % 100 == 0 && !last.empty()) {
      std::ostringstream x;
      x << "upd " << agent.updates() << " wm " << fmt(last["wm/loss"]) << " img " << fmt(last["wm/image"])
        << " kl " << fmt(last["wm/kl"]) << " | hw ret " << fmt(last["highway/return"]) << " ex ret "
        << fmt(last["explorer/return"]) << " ach ret " << fmt(last["achiever/return"]) << " | lm "
        << static_cast<int>(last["landmarks/in_use"]) << " arrive " << highway.arrivals << "/" << highway.picks
        << " still " << std::lround(100 * still.share()) << "% phase " << core::phaseName(agent.info().phase);
      progress.update(st.frames, x.str());
    }
    if (!last.empty() && agent.updates() % 50 == 0 && st.frames % cfg.train.train_every == 0) {
      metrics << "{\"frames\": " << st.frames << ", \"updates\": " << agent.updates() << ", \"wall_s\": "
              << std::lround(wallSeconds());
      for (const auto& [k, v] : last) metrics << ", \"" << k << "\": " << (std::isfinite(v) ? v : -1e30);
      metrics << ", \"highway_arrivals\": " << highway.arrivals << ", \"highway_picks\": " << highway.picks
              << ", \"acting_still\": " << still.share() << "}\n";
      metrics.flush();
    }
    if (kept && st.frames >= next_fidelity && acting) {
      // The next multiple of fidelity_every: once after the seed frames, not once per multiple
      // that passed during them.
      next_fidelity = (st.frames / cfg.train.fidelity_every + 1) * cfg.train.fidelity_every;
      const Metrics fm = replayFidelity(agent, replay);
      if (!fm.empty()) {
        metrics << "{\"frames\": " << st.frames << ", \"updates\": " << agent.updates() << ", \"wall_s\": "
                << std::lround(wallSeconds());
        for (const auto& [k, v] : fm) metrics << ", \"" << k << "\": " << (std::isfinite(v) ? v : -1e30);
        metrics << "}\n";
        metrics.flush();
        drawRunCurves(o.out, out);
        if (fm.count("fidelity/pos_k15"))
          out << "fidelity at frame " << st.frames << ": imagined pose error " << std::setprecision(3)
              << fm.at("fidelity/pos_k5") << " (k=5), " << fm.at("fidelity/pos_k15") << " (k=15), share "
              << 100 * fm.at("fidelity/share_k15") << "% (k=15), probe floor " << fm.at("fidelity/floor")
              << ", goal latent " << fm.at("fidelity/goal") << std::defaultfloat << "\n";
      }
    }
    if (st.frames >= next_ckpt || dir.checkpointDue(cfg.train.checkpoint_seconds)) {
      checkpoint();
      next_ckpt = st.frames + cfg.train.checkpoint_every;
    }
    if (st.frames >= next_eval) {
      // At the run's last frame the final evaluation (below) is this one: not twice.
      if (hooks.evaluate && !(o.final_eval && st.frames >= o.frames)) {
        std::string dir = o.out + "/eval_" + std::to_string(st.frames);
        agent.buildRoutes(replay, out);  // agent.route.mode graph: from the replay as it is now
        core::EvalReport r = hooks.evaluate(agent, dir);
        recordEval(o.out, st.frames, wallSeconds(), r, out);
        out << "eval at frame " << st.frames << ": success " << std::fixed << std::setprecision(1)
            << 100 * r.successRate() << "%\n" << std::defaultfloat;
        agent.beginExplore();
      }
      next_eval = evalAfter(st.frames);
    }
  }
  checkpoint();
  if (stopped) {
    out << "stopped at frame " << st.frames << "; checkpoint " << ckpt << " (resume with the same options)"
        << std::endl;
    return hooks.stopped_exit_code ? hooks.stopped_exit_code() : 0;
  }
  progress.update(st.frames, "done", true);
  if (o.final_eval && hooks.evaluate) {
    agent.buildRoutes(replay, out);
    core::EvalReport r = hooks.evaluate(agent, o.out + "/eval");
    recordEval(o.out, st.frames, st.seconds, r, out);
    out << "final success rate " << std::fixed << std::setprecision(1) << 100 * r.successRate() << "% ("
        << o.kind << ", " << env->name() << ", " << st.frames << " frames); details in " << o.out << "/eval\n"
        << std::defaultfloat;
  }
  return 0;
}

}  // namespace drs::agent

#include "dr_strategy/learn/wm_tools.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <torch/torch.h>
#include <torch/csrc/autograd/profiler_legacy.h>

#include "dr_strategy/core/atomic_file.hpp"
#include "dr_strategy/core/error.hpp"
#include "dr_strategy/core/image.hpp"
#include "dr_strategy/core/progress.hpp"
#include "dr_strategy/core/replay.hpp"
#include "dr_strategy/core/run_dir.hpp"
#include "dr_strategy/core/yaml_util.hpp"
#include "dr_strategy/learn/fidelity_torch.hpp"
#include "dr_strategy/learn/wm_trainer.hpp"

namespace drs::learn {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); }

// [3, S, S] float in [0, 1] -> rgb8 image.
core::Image toImage(const torch::Tensor& chw) {
  auto t = chw.detach().cpu().clamp(0, 1).mul(255).round().to(torch::kUInt8).permute({1, 2, 0}).contiguous();
  core::Image im(static_cast<int>(t.size(1)), static_cast<int>(t.size(0)));
  std::memcpy(im.data.data(), t.data_ptr(), im.data.size());
  return im;
}

std::string fmt(double v, int prec = 4) {
  std::ostringstream s;
  s << std::setprecision(prec) << v;
  return s.str();
}

// Copies steps [from, to) of `src` into a new buffer.
core::ReplayBuffer slice(const core::ReplayBuffer& src, std::uint64_t from, std::uint64_t to) {
  core::ReplayConfig c = src.config();
  c.capacity = std::max<std::uint64_t>(1, to - from);
  c.chunk = c.capacity;
  core::ReplayBuffer out(c);
  for (std::uint64_t g = from; g < to; ++g)
    out.add(src.frame(g), src.action(g), src.isFirst(g) || g == from, src.isLast(g),
            c.state_dim > 0 ? src.state(g) : nullptr, src.stream(g));
  return out;
}

}  // namespace

core::ReplayBuffer loadReplayData(RunConfig& run, const std::string& dir, std::ostream& out) {
  int image_size = 0, action_dim = 0, state_dim = 0;
  if (!core::ReplayBuffer::probe(dir, &image_size, &action_dim, &state_dim))
    throw core::DataError(dir + ": no replay chunks (make some with drs collect)");
  if (image_size != run.world_model.image_size)
    throw core::ConfigError(run.name + ": world_model.image_size",
                      "preset expects " + std::to_string(run.world_model.image_size) + "x" +
                          std::to_string(run.world_model.image_size) + " frames, " + dir + " holds " +
                          std::to_string(image_size) + "x" + std::to_string(image_size) +
                          " (collect with --image-size " + std::to_string(run.world_model.image_size) + ")");
  run.world_model.action_dim = action_dim;
  core::ReplayConfig rc;
  rc.capacity = run.replay.capacity;
  rc.chunk = std::min<std::uint64_t>(run.replay.chunk, rc.capacity);
  rc.image_size = image_size;
  rc.action_dim = action_dim;
  rc.state_dim = state_dim;
  core::ReplayBuffer replay(rc);
  const core::ReplayLoadReport rep = replay.load(dir);
  out << "data: " << dir << ": " << replay.size() << " steps from " << rep.chunks_loaded << " chunks ("
      << rep.chunks_skipped << " skipped), " << image_size << "x" << image_size << ", action_dim " << action_dim
      << std::endl;
  return replay;
}

int trainWorldModel(const TrainWmOptions& o, std::ostream& out) {
  if (o.data_dir.empty() || o.out_dir.empty())
    throw core::InvalidInput("train-wm: --data DIR and --out RUN are required");
  const core::RunDirectory run_dir(o.out_dir);
  run_dir.create();
  run_dir.removeTemps(out);
  const bool resume = std::filesystem::exists(run_dir.checkpointPath()) && std::filesystem::exists(run_dir.configPath());
  RunConfig cfg = loadRunConfig(resume ? run_dir.configPath() : o.preset, o.overrides);
  if (o.threads > 0) cfg.threads = o.threads;
  core::ReplayBuffer all = loadReplayData(cfg, o.data_dir, out);
  const auto& tw = cfg.train_wm;
  const int eval_len = tw.eval_context + tw.eval_horizon;
  const std::uint64_t cut = all.begin() + static_cast<std::uint64_t>((1.0 - tw.holdout) * all.size());
  if (cut - all.begin() < static_cast<std::uint64_t>(cfg.world_model.length) ||
      all.end() - cut < static_cast<std::uint64_t>(eval_len))
    throw core::DataError(o.data_dir + ": " + std::to_string(all.size()) + " steps are too few for sequences of " +
                    std::to_string(cfg.world_model.length) + " and a held-out " + fmt(tw.holdout, 2) +
                    " share with sequences of " + std::to_string(eval_len));
  core::ReplayBuffer train = slice(all, all.begin(), cut);
  core::ReplayBuffer held = slice(all, cut, all.end());
  out << "train: " << train.size() << " steps, held out: " << held.size() << " (newest)" << std::endl;

  const std::string ckpt = run_dir.checkpointPath();
  WorldModelTrainer trainer(cfg);
  if (resume) {
    trainer.load(ckpt);
    out << "resuming " << ckpt << " at update " << trainer.updates() << " (its config.yaml)" << std::endl;
  }
  {
    std::ostringstream d;
    d << "data: " << fs::absolute(o.data_dir).string() << "\nholdout_begin: " << cut << "\n";
    core::atomicWriteText((fs::path(o.out_dir) / "train_wm.yaml").string(), d.str());
  }
  run_dir.writeConfig(dumpRunConfig(trainer.config()));
  out << "model: " << countParameters(*trainer.model()) << " parameters, preset " << cfg.name << ", "
      << cfg.threads << " threads, device " << cfg.device << std::endl;

  // Fidelity on the held-out tail every tw.fidelity_every updates, against the wall time spent
  // training (the measurement's own time left out), appended to RUN/fidelity.jsonl.
  double train_seconds = 0;
  {
    const std::string fj = (fs::path(o.out_dir) / "fidelity.jsonl").string();
    if (trainer.updates() > 0 && fs::exists(fj)) {
      std::ifstream in(fj);
      for (std::string line; std::getline(in, line);) {
        const auto p = line.find("\"wall_s\": ");
        if (p != std::string::npos) train_seconds = std::stod(line.substr(p + 10));
      }
    }
  }
  std::ofstream fid_log;
  if (tw.fidelity_every > 0) fid_log.open((fs::path(o.out_dir) / "fidelity.jsonl").string(), std::ios::app);
  auto fidelityPoint = [&] {
    FidelitySpec spec;
    spec.context = tw.eval_context;
    spec.horizons = {1, 3, 5, 10, 15};
    spec.sequences = 64;
    // The spec's default probe, k-NN over 80,000 latents: cheap enough for every point.
    spec.strip_sequences = 0;
    auto r = measureFidelity(*trainer.model(), {&train, train.begin(), train.end()}, {&held, held.begin(), held.end()}, spec);
    trainer.model()->train();
    std::string json = fidelityJson(r);
    json.pop_back();  // its newline
    fid_log << "{\"updates\": " << trainer.updates() << ", \"wall_s\": " << fmt(train_seconds, 6)
            << ", \"result\": " << json << "}\n";
    fid_log.flush();
    if (r.has_pose)
      out << "fidelity at update " << trainer.updates() << " (" << fmt(train_seconds / 60, 3)
          << " min): pose error k=5 " << fmt(r.rows[2].pos_error, 3) << ", k=15 " << fmt(r.rows[4].pos_error, 3)
          << " (true move " << fmt(r.rows[4].true_move, 3) << ", share " << fmt(100 * r.rows[4].share, 3)
          << "%), probe floor " << fmt(r.floor_pos, 3) << ", goal latent " << fmt(r.goal_pos, 3) << "; image MSE k=15 " << fmt(r.rows[4].mse_model, 3)
          << " vs copy " << fmt(r.rows[4].mse_copy, 3) << std::endl;
  };
  const std::int64_t start_updates = trainer.updates();
  // Progress counts this session's updates (rate and ETA stay right for a resumed run).
  core::Progress progress("train-wm", static_cast<std::uint64_t>(std::max<std::int64_t>(0, o.updates - start_updates)),
                    out, 5.0);
  int consecutive_skips = 0;
  WmUpdate last;
  while (trainer.updates() < o.updates) {
    if (o.stop && o.stop()) {
      trainer.save(ckpt);
      out << "stopped at update " << trainer.updates() << "; checkpoint " << ckpt
          << " (rerun the same command to resume)" << std::endl;
      return 0;
    }
    const auto t_update = Clock::now();
    last = trainer.update(train);
    train_seconds += seconds(t_update);
    if (!last.applied) {
      out << "warning: non-finite loss or gradient, update skipped (" << trainer.skipped()
          << " skipped so far)" << std::endl;
      if (++consecutive_skips >= 20) throw core::DataError("train-wm: 20 consecutive non-finite updates, stopping");
      continue;
    }
    consecutive_skips = 0;
    const auto n = trainer.updates();
    const auto& m = last.metrics;
    if (n % tw.log_every == 0 || n == o.updates) {
      std::ostringstream extra;
      extra << "update " << n << " loss " << fmt(m.at("loss")) << " image " << fmt(m.at("image")) << " kl " << fmt(m.at("kl"))
            << " embed " << fmt(m.at("embed"));
      for (const char* k : {"prior_image", "prior_embed", "inverse", "overshoot", "compass"})  // the switched-on losses
        if (m.count(k)) extra << " " << k << " " << fmt(m.at(k));
      extra << " gnorm " << fmt(m.at("grad_norm"), 3) << " skipped " << trainer.skipped();
      progress.update(static_cast<std::uint64_t>(n - start_updates), extra.str(), n == o.updates);
    }
    if (n % tw.checkpoint_every == 0) trainer.save(ckpt);
    if (tw.fidelity_every > 0 && n % tw.fidelity_every == 0) fidelityPoint();
  }
  trainer.save(ckpt);
  out << "checkpoint: " << ckpt << " (update " << trainer.updates() << ", " << trainer.skipped()
      << " skipped)" << std::endl;

  // Open-loop evaluation on held-out sequences (fixed starts, evenly spread).
  std::vector<std::uint64_t> starts;
  const std::uint64_t span = held.end() - eval_len - held.begin();
  for (int i = 0; i < tw.eval_sequences; ++i)
    starts.push_back(held.begin() + span * i / std::max(1, tw.eval_sequences - 1));
  auto batch = held.gather(starts, eval_len);
  auto in = toInputs(batch, trainer.device());
  trainer.model()->eval();
  auto ol = trainer.model()->openLoop(in, tw.eval_context, tw.eval_horizon);
  auto mm = ol.mse_model.cpu(), mc = ol.mse_copy.cpu();
  std::ostringstream ev;
  ev << "updates: " << trainer.updates() << "\ncontext: " << tw.eval_context << "\nhorizon: " << tw.eval_horizon
     << "\nsequences: " << tw.eval_sequences << "\nmse_model: [";
  for (int k = 0; k < tw.eval_horizon; ++k) ev << (k ? ", " : "") << fmt(mm[k].item<double>());
  ev << "]\nmse_copy_last: [";
  for (int k = 0; k < tw.eval_horizon; ++k) ev << (k ? ", " : "") << fmt(mc[k].item<double>());
  ev << "]\nmean_mse_model: " << fmt(mm.mean().item<double>()) << "\nmean_mse_copy_last: "
     << fmt(mc.mean().item<double>()) << "\n";
  core::atomicWriteText((fs::path(o.out_dir) / "eval.yaml").string(), ev.str());
  out << "open-loop " << tw.eval_horizon << "-step image MSE on " << tw.eval_sequences
      << " held-out sequences: model " << fmt(mm.mean().item<double>()) << ", copy-last-frame "
      << fmt(mc.mean().item<double>()) << std::endl;

  // PNG strip: per sequence, a row of real frames and a row of model frames (reconstructed in
  // the context, imagined after it).
  const int rows = std::min(4, tw.eval_sequences);
  const int cols = eval_len;
  const int up = std::max(1, 128 / cfg.world_model.image_size);
  std::vector<core::Image> tiles;
  for (int b = 0; b < rows; ++b) {
    for (int t = 0; t < cols; ++t)
      tiles.push_back(core::upscaleNearest(
          toImage(t < tw.eval_context ? ol.context[b][t] : ol.truth[b][t - tw.eval_context]), up));
    for (int t = 0; t < cols; ++t)
      tiles.push_back(core::upscaleNearest(
          toImage(t < tw.eval_context ? ol.recon[b][t] : ol.pred[b][t - tw.eval_context]), up));
  }
  const std::string png = (fs::path(o.out_dir) / "openloop.png").string();
  core::savePng(core::tile(tiles, cols, 2), png);
  out << "strip: " << png << " (pairs of rows: real / model; the first " << tw.eval_context
      << " model frames are reconstructions, the rest imagined)" << std::endl;
  return 0;
}

bool readTrainWmData(const std::string& run_dir, TrainWmData* d) {
  const std::string path = (fs::path(run_dir) / "train_wm.yaml").string();
  if (!fs::exists(path)) return false;
  try {
    YAML::Node n = YAML::LoadFile(path);
    d->data_dir = n["data"].as<std::string>();
    d->holdout_begin = n["holdout_begin"].as<std::uint64_t>();
  } catch (const YAML::Exception& e) {
    throw core::DataError(path + ": " + e.what());
  }
  return true;
}

FidelityResult wmRunFidelity(const std::string& run_dir, const ReplayRange& probe, const ReplayRange& held,
                             const FidelitySpec& spec, int threads) {
  const std::string ckpt = (fs::path(run_dir) / "checkpoint.pt").string();
  if (!fs::exists(ckpt)) throw core::DataError(run_dir + ": no checkpoint.pt (train one with drs train-wm)");
  RunConfig cfg = checkpointConfig(ckpt);
  if (threads > 0) cfg.threads = threads;
  WorldModelTrainer trainer(cfg);
  trainer.load(ckpt);
  return measureFidelity(*trainer.model(), probe, held, spec);
}

namespace {

// Forward FLOPs of one world-model update's forward pass (multiply-adds x 2).
double forwardFlops(const WorldModelConfig& c) {
  const double N = static_cast<double>(c.batch) * c.length;
  double f = 0;
  int s = c.image_size, in = 3;
  for (std::size_t i = 0; i < c.encoder.kernels.size(); ++i) {
    const int k = c.encoder.kernels[i], out = c.encoder.depth << i;
    s = (s - k) / 2 + 1;
    f += 2.0 * s * s * out * in * k * k;
    in = out;
  }
  const int n = static_cast<int>(c.decoder.kernels.size());
  const bool ls = c.decoder.linear_start;
  const int first_out = c.decoder.layerChannels(0, n), k0 = c.decoder.kernels[0];
  f += ls ? 2.0 * c.featDim() * first_out * k0 * k0 : 2.0 * c.featDim() * 32 * c.decoder.depth;
  int side = ls ? k0 : 1, prev = ls ? first_out : 32 * c.decoder.depth;
  for (int i = ls ? 1 : 0; i < n; ++i) {
    const int out = c.decoder.layerChannels(i, n);
    const int k = c.decoder.kernels[i];
    f += 2.0 * side * side * prev * out * k * k;  // transposed conv: every input pixel x kernel
    side = (side - 1) * 2 + k;
    prev = out;
  }
  const auto& r = c.rssm;
  const double sc = r.stochDim(), E = c.embedDim();
  f += 2.0 * ((sc + c.action_dim) * r.hidden + (r.hidden + r.deter) * 3 * r.deter + r.deter * r.hidden +
              r.hidden * r.stoch * r.paramsPer() + (r.deter + E) * r.hidden + r.hidden * r.stoch * r.paramsPer());
  double last = c.featDim();
  for (int i = 0; i < c.embed_head.layers; ++i) {
    f += 2.0 * last * c.embed_head.units;
    last = c.embed_head.units;
  }
  f += 2.0 * last * E;
  return f * N;
}

}  // namespace

int benchWorldModel(const BenchWmOptions& o, std::ostream& out) {
  RunConfig cfg = loadRunConfig(o.preset, o.overrides);
  cfg.threads = o.threads;
  cfg.world_model.action_dim = o.action_dim;
  WorldModelTrainer trainer(cfg);
  const auto& wm = cfg.world_model;
  const int64_t B = wm.batch, T = wm.length, S = wm.image_size;
  // Synthetic data: smooth random images (a blurred noise field per sequence, drifting), random
  // actions, an episode start at t = 0. Timing does not depend on the content.
  torch::manual_seed(cfg.seed);
  WmInputs in;
  {
    auto base = torch::rand({B, 1, 3, S / 4 + 2, S / 4 + 2});
    auto drift = torch::linspace(0, 1, T).view({1, T, 1, 1, 1});
    auto seq = (base + 0.3 * drift * torch::rand({B, 1, 3, S / 4 + 2, S / 4 + 2})).clamp(0, 1);
    auto img = torch::nn::functional::interpolate(
        seq.expand({B, T, 3, S / 4 + 2, S / 4 + 2}).reshape({B * T, 3, S / 4 + 2, S / 4 + 2}),
        torch::nn::functional::InterpolateFuncOptions().size(std::vector<int64_t>{S, S}).mode(torch::kBilinear).align_corners(false));
    in.image = img.mul(255).to(torch::kUInt8).view({B, T, 3, S, S}).permute({0, 1, 3, 4, 2}).contiguous().to(trainer.device());
    in.action = (torch::rand({B, T, o.action_dim}) * 2 - 1).to(trainer.device());
    in.is_first = torch::zeros({B, T}).to(trainer.device());
    in.is_first.select(1, 0).fill_(1);
  }
  out << "bench wm: preset " << cfg.name << ", batch " << B << " x " << T << ", image " << S << ", "
      << countParameters(*trainer.model()) << " parameters, " << torch::get_num_threads() << " threads"
      << std::endl;
  for (int i = 0; i < o.warmup; ++i) trainer.update(in);
  std::vector<double> times;
  for (int i = 0; i < o.updates; ++i) {
    auto t0 = Clock::now();
    auto u = trainer.update(in);
    times.push_back(seconds(t0));
    out << "update " << i << ": " << fmt(times.back(), 4) << " s, loss " << fmt(u.metrics["loss"]) << std::endl;
  }
  if (o.profile) {
    // Phases of one update, each timed separately (forward pieces rerun; CPU ops are synchronous).
    auto model = trainer.model();
    std::map<std::string, double> ph;
    auto time = [&](const std::string& name, const std::function<void()>& f) {
      auto t0 = Clock::now();
      f();
      ph[name] = seconds(t0);
    };
    {
      torch::NoGradGuard ng;
      torch::Tensor x, e, feat;
      RssmObservation obs;
      time("encoder fwd", [&] { x = model->preprocess(in.image); e = model->encoder->forward(model->encoderInput(x, B, T, in.is_first)).view({B, T, -1}); });
      time("rssm observe fwd", [&] { obs = model->rssm->observe(model->postInput(e, in.compass), in.action, in.is_first); });
      feat = model->rssm->feat(obs.post).flatten(0, 1);
      time("decoder fwd", [&] { model->decoder->forward(feat); });
      time("embed head fwd", [&] { model->embed_head->forward(feat); });
    }
    WmLoss l;
    time("loss fwd (all)", [&] { l = model->loss(in); });
    time("backward (all)", [&] { l.total.backward(); });
    for (auto& p : model->parameters()) p.mutable_grad() = torch::Tensor();
    for (const auto& [k, v] : ph) out << "profile: " << std::left << std::setw(18) << k << fmt(v, 4) << " s" << std::endl;
  }
  if (!o.trace.empty()) {
    torch::autograd::profiler::RecordProfile guard(o.trace);
    trainer.update(in);
    out << "trace: " << o.trace << std::endl;
  }
  std::vector<double> sorted = times;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted.empty() ? 0.0 : sorted[sorted.size() / 2];
  const double flops = 3.0 * forwardFlops(wm);  // forward + backward ~ 3x forward
  out << "gflop_per_update=" << fmt(flops / 1e9, 4) << " gflops_achieved=" << fmt(flops / 1e9 / median, 4)
      << std::endl;
  out << "s_per_update=" << fmt(median, 5) << std::endl;
  return 0;
}

}  // namespace drs::learn

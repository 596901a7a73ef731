#include "dr_strategy/learn/wm_trainer.hpp"

#include "dr_strategy/core/error.hpp"

namespace drs::learn {

namespace {
constexpr const char* kFormat = "dr_strategy.world_model.v1";
}

WorldModelTrainer::WorldModelTrainer(const RunConfig& config)
    : config_(config), device_(parseDevice(config.device)), rng_(config.seed) {
  torch::set_num_threads(config.threads);
  torch::manual_seed(config.seed);
  model_ = WorldModel(config.world_model);
  model_->to(device_);
  opt_ = std::make_unique<ModelOptimizer>(model_->parameters(), config.world_model.opt, "model");
}

WmUpdate WorldModelTrainer::update(const WmInputs& in) {
  WmUpdate u;
  model_->train();
  u.out = model_->loss(in);
  auto r = opt_->step(u.out.total);
  u.applied = r.applied;
  u.metrics["loss"] = r.loss;
  u.metrics["grad_norm"] = r.grad_norm;
  u.metrics["kl"] = u.out.kl_value.item<double>();
  u.metrics["kl_loss"] = u.out.kl_loss.item<double>();
  u.metrics["image"] = u.out.image_loss.item<double>();
  u.metrics["embed"] = u.out.embed_loss.item<double>();
  if (u.out.prior_image_loss.defined()) u.metrics["prior_image"] = u.out.prior_image_loss.item<double>();
  if (u.out.prior_embed_loss.defined()) u.metrics["prior_embed"] = u.out.prior_embed_loss.item<double>();
  if (u.out.inverse_loss.defined()) u.metrics["inverse"] = u.out.inverse_loss.item<double>();
  if (u.out.overshoot_loss.defined()) u.metrics["overshoot"] = u.out.overshoot_loss.item<double>();
  if (u.out.compass_loss.defined()) u.metrics["compass"] = u.out.compass_loss.item<double>();
  for (const auto& [k, v] : u.metrics)
    if (!std::isfinite(v) && u.applied) {
      // A metric that is not part of the gradient (none today) went bad: report, do not hide.
      u.metrics["nonfinite_metric"] = 1;
    }
  return u;
}

WmUpdate WorldModelTrainer::update(const core::ReplayBuffer& replay) {
  const auto& wm = config_.world_model;
  return update(toInputs(replay.sample(wm.batch, wm.length, rng_), device_));
}

void WorldModelTrainer::save(const std::string& path) const {
  CheckpointWriter w;
  w.text("format", kFormat);
  w.text("config", dumpRunConfig(config_));
  w.module("world_model", *model_);
  w.optimizer("world_model", *opt_);
  w.integer("updates", opt_->applied());
  w.rng("rng", rng_);
  w.write(path);
}

RunConfig checkpointConfig(const std::string& path) {
  CheckpointReader r(path);
  return checkpointConfig(r, path);
}

RunConfig checkpointConfig(CheckpointReader& r, const std::string& path) {
  if (r.text("format") != kFormat) throw core::DataError(path + ": not a world-model checkpoint");
  core::YamlField f = core::YamlField::parse(r.text("config"), path + " (stored config)");
  RunConfig c;
  c.root = f.node();
  c.name = path;
  c.device = f["device"].as<std::string>();
  c.threads = f["threads"].as<int>();
  c.seed = static_cast<std::uint64_t>(f["seed"].as<int>());
  c.world_model = parseWorldModel(f["world_model"]);
  return c;
}

void WorldModelTrainer::load(const std::string& path) {
  CheckpointReader r(path);
  const RunConfig stored = checkpointConfig(r, path);
  auto diff = architectureDiff(stored.world_model, config_.world_model);
  if (!diff.empty()) {
    std::string msg = "checkpoint was made with another architecture (checkpoint vs current):";
    for (const auto& d : diff) msg += "\n  " + d;
    throw core::ConfigError(path, msg);
  }
  r.module("world_model", *model_);
  model_->to(device_);
  r.optimizer("world_model", *opt_);
  r.rng("rng", rng_);
}

}  // namespace drs::learn

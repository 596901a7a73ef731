#include "dr_strategy/learn/actor_critic.hpp"

#include "dr_strategy/learn/random.hpp"

#include <cmath>
#include <stdexcept>

namespace drs::learn {

ActorImpl::ActorImpl(const ActorCriticSpec& s) : min_std_(s.min_std), truncated_(s.dist == "truncated") {
  if (s.dist != "clipped" && s.dist != "truncated")
    throw std::invalid_argument("actor distribution '" + s.dist + "': clipped or truncated");
  net_ = register_module("net", Mlp(s.input, 2 * s.action_dim, s.layers, s.units));
}

std::pair<torch::Tensor, torch::Tensor> ActorImpl::rawDist(const torch::Tensor& input) {
  auto out = net_->forward(input).chunk(2, -1);
  return {out[0], 2.0 * torch::sigmoid(out[1] / 2.0) + min_std_};
}

std::pair<torch::Tensor, torch::Tensor> ActorImpl::dist(const torch::Tensor& input) {
  auto [mu, std] = rawDist(input);
  return {torch::tanh(mu), std};
}

torch::Tensor ActorImpl::act(const torch::Tensor& input, bool sample, ActorRecord* record) {
  auto [mu, std] = rawDist(input);
  if (record) {
    record->mu.push_back(mu);
    record->std.push_back(std);
  }
  auto mean = torch::tanh(mu);
  if (!sample) return mean;
  if (truncated_) return truncatedSample(mean, std);
  // A Normal clipped to the action range. The clip's own gradient (zero outside the range) is
  // the exact reparameterised gradient of this distribution, point masses at +-1 included.
  // A straight-through clip instead hides from the std what saturated samples cost, and the std
  // then drifts up to its maximum (measured: highway std 1.1 -> 2.1 in 10k frames).
  return (mean + std * normalLike(mean)).clamp(-1.0, 1.0);
}

torch::Tensor ActorCritic::act(const torch::Tensor& input, ActorRecord& record) {
  return actor->act(input, true, &record);
}

torch::Tensor ActorImpl::truncatedSample(const torch::Tensor& mean, const torch::Tensor& std) {
  // The mean is inside (-1, 1), so the interval's CDF range always holds 0.5: no far-tail loss.
  auto lo = torch::special::ndtr((-1.0 - mean) / std), hi = torch::special::ndtr((1.0 - mean) / std);
  auto p = (lo + uniformLike(mean) * (hi - lo)).clamp(1e-6, 1.0 - 1e-6);
  auto x = mean + std * torch::special::ndtri(p);
  // Rounding can put a draw on a bound: keep it inside, with the draw's own gradient (DreamerV2).
  auto inside = x.clamp(-1.0 + 1e-6, 1.0 - 1e-6);
  return x + (inside - x).detach();
}

torch::Tensor ActorImpl::logProb(const torch::Tensor& mean, const torch::Tensor& std, const torch::Tensor& action) const {
  constexpr double kHalfLog2Pi = 0.91893853320467274;
  auto z = (action - mean) / std;
  auto inside = -0.5 * z.pow(2) - torch::log(std) - kHalfLog2Pi;
  if (truncated_) {
    auto mass = torch::special::ndtr((1.0 - mean) / std) - torch::special::ndtr((-1.0 - mean) / std);
    return (inside - torch::log(mass.clamp_min(1e-12))).sum(-1);
  }
  auto upper = torch::special::log_ndtr((mean - 1.0) / std);   // P(sample >= 1)
  auto lower = torch::special::log_ndtr((-1.0 - mean) / std);  // P(sample <= -1)
  auto lp = torch::where(action >= 1.0, upper, torch::where(action <= -1.0, lower, inside));
  return lp.sum(-1);
}

torch::Tensor lambdaReturn(const torch::Tensor& reward, const torch::Tensor& value, double discount,
                           double lambda) {
  const int64_t h = reward.size(0);
  std::vector<torch::Tensor> out(h);
  const auto r = reward.unbind(0), v = value.unbind(0);  // one backward each, not h selects
  torch::Tensor next = v[h];
  for (int64_t t = h - 1; t >= 0; --t) {
    next = r[t] + discount * ((1.0 - lambda) * v[t + 1] + lambda * next);
    out[t] = next;
  }
  return torch::stack(out, 0);
}

ActorCritic::ActorCritic(std::string name, const ActorCriticSpec& spec, const torch::Device& device)
    : name_(std::move(name)), spec_(spec) {
  actor = Actor(spec);
  critic = Mlp(spec.input, 1, spec.layers, spec.units);
  slow_critic = Mlp(spec.input, 1, spec.layers, spec.units);
  actor->to(device);
  critic->to(device);
  slow_critic->to(device);
  for (auto& p : slow_critic->parameters()) p.requires_grad_(false);
  copySlow();
  actor_opt_ = std::make_unique<ModelOptimizer>(actor->parameters(), spec.actor_opt, name_ + "_actor");
  critic_opt_ = std::make_unique<ModelOptimizer>(critic->parameters(), spec.critic_opt, name_ + "_critic");
}

void ActorCritic::copySlow() {
  torch::NoGradGuard ng;
  auto src = critic->parameters();
  auto dst = slow_critic->parameters();
  for (size_t i = 0; i < src.size(); ++i) dst[i].copy_(src[i]);
}

std::map<std::string, double> ActorCritic::update(const torch::Tensor& input, const torch::Tensor& reward,
                                                  const torch::Tensor& action, const ActorRecord* record,
                                                  const torch::Tensor& extra_loss) {
  const int64_t h = reward.size(0);
  // Discount weights: the weight of step t is γ^t (no learned continuation here).
  auto weight = torch::pow(torch::full({h, 1}, spec_.discount, reward.options()),
                           torch::arange(h, reward.options()).unsqueeze(1));
  auto value = slow_critic->forward(input).squeeze(-1);  // [H + 1, N], graph through input
  if (!spec_.value_grad) value = value.detach();
  auto ret = lambdaReturn(reward, value, spec_.discount, spec_.lambda);
  torch::Tensor mu, std;
  if (record && static_cast<int64_t>(record->mu.size()) == h && h > 0 && record->mu[0].requires_grad() &&
      torch::GradMode::is_enabled()) {
    mu = torch::stack(record->mu, 0);  // [H, N, A], the rollout's actor passes
    std = torch::stack(record->std, 0);
  } else {
    std::tie(mu, std) = actor->rawDist(input.slice(0, 0, h).detach());
  }
  auto entropy = torch::log(std).sum(-1);  // Gaussian entropy up to a constant
  const double mix = spec_.reinforce;
  auto objective = ret;
  if (mix > 0) {
    if (!action.defined()) throw std::invalid_argument(name_ + ": REINFORCE needs the imagined actions");
    // The baseline is the slow critic's value of the state the action was taken in.
    auto advantage = (ret - value.slice(0, 0, h)).detach();
    auto logp = actor->logProb(torch::tanh(mu), std, action.slice(0, 1, h + 1).detach());
    objective = (1 - mix) * ret + mix * logp * advantage;
  }
  auto actor_loss = -(weight * objective).mean() - spec_.entropy * (weight * entropy).mean();
  if (spec_.mean_bound > 0) actor_loss = actor_loss + (mu.abs() - spec_.mean_bound).relu().pow(2).mean();
  if (extra_loss.defined()) actor_loss = actor_loss + extra_loss;
  StepResult a = actor_opt_->step(actor_loss);

  auto v = critic->forward(input.slice(0, 0, h).detach()).squeeze(-1);
  auto critic_loss = 0.5 * (weight * (v - ret.detach()).pow(2)).mean();
  StepResult c = critic_opt_->step(critic_loss);
  if (++updates_ % spec_.slow_every == 0) copySlow();

  std::map<std::string, double> m;
  m[name_ + "/actor_loss"] = a.loss;
  m[name_ + "/critic_loss"] = c.loss;
  m[name_ + "/return"] = ret.mean().item<double>();
  m[name_ + "/reward"] = reward.mean().item<double>();
  m[name_ + "/std"] = std.mean().item<double>();
  m[name_ + "/saturated"] = (mu.abs() > 2.65).to(torch::kFloat).mean().item<double>();  // |tanh mu| > 0.99
  m[name_ + "/skipped"] = static_cast<double>(actor_opt_->skipped() + critic_opt_->skipped());
  return m;
}

torch::Tensor ActorCritic::meanReturn(const torch::Tensor& input, const torch::Tensor& reward) {
  torch::NoGradGuard ng;
  auto value = slow_critic->forward(input).squeeze(-1);
  return lambdaReturn(reward, value, spec_.discount, spec_.lambda).mean(0);
}

void ActorCritic::save(CheckpointWriter& w) const {
  w.module(name_ + "/actor", *actor);
  w.module(name_ + "/critic", *critic);
  w.module(name_ + "/slow_critic", *slow_critic);
  w.optimizer(name_ + "/actor_opt", *actor_opt_);
  w.optimizer(name_ + "/critic_opt", *critic_opt_);
  w.integer(name_ + "/updates", updates_);
}

void ActorCritic::load(CheckpointReader& r) {
  r.module(name_ + "/actor", *actor);
  r.module(name_ + "/critic", *critic);
  r.module(name_ + "/slow_critic", *slow_critic);
  r.optimizer(name_ + "/actor_opt", *actor_opt_);
  r.optimizer(name_ + "/critic_opt", *critic_opt_);
  updates_ = r.integer(name_ + "/updates");
}

FreezeGuard::FreezeGuard(std::vector<torch::nn::Module*> modules) {
  for (auto* m : modules)
    for (auto& p : m->parameters())
      if (p.requires_grad()) {
        p.requires_grad_(false);
        params_.push_back(p);
      }
}

FreezeGuard::~FreezeGuard() {
  for (auto& p : params_) p.requires_grad_(true);
}

}  // namespace drs::learn

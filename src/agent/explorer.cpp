#include "dr_strategy/agent/explorer.hpp"

#include <algorithm>
#include <cmath>

#include "dr_strategy/learn/checkpoint.hpp"
#include "dr_strategy/learn/random.hpp"

namespace drs::agent {

using learn::RssmState;

Explorer::Explorer(const AgentConfig& cfg, const learn::ActorCriticSpec& spec, learn::Ensemble ensemble, int feat_dim,
                   int action_dim, torch::Device device)
    : Fd_(feat_dim),
      A_(action_dim),
      ensemble_(std::move(ensemble)),
      opt_(std::make_unique<learn::ModelOptimizer>(ensemble_->parameters(), cfg.explorer.opt, "ensemble")),
      ac_("explorer", spec, device) {}

double Explorer::learnEnsemble(const torch::Tensor& feat, const torch::Tensor& action, const torch::Tensor& embed) {
  const std::int64_t T = feat.size(1), E = embed.size(2);
  auto x = torch::cat({feat.slice(1, 0, T - 1), action.slice(1, 1, T)}, -1).reshape({-1, Fd_ + A_});
  auto target = embed.slice(1, 1, T).reshape({-1, E});
  return opt_->step(ensemble_->loss(x, target)).loss;
}

std::map<std::string, double> Explorer::learn(const ImagineBatch& b, const torch::Tensor& landmark_deters,
                                              const torch::Tensor& landmark_starts, std::uint64_t seed) {
  learn::GeneratorScope gen(seed);
  const int H = b.horizon;
  // Landmark states: decoded deter plus a prior sample of the stochastic part.
  RssmState lstart = selectRows(b.rssm.priorFromDeter(landmark_deters, true), landmark_starts);
  RssmState both{torch::cat({lstart.logits, b.start.logits}), torch::cat({lstart.stoch, b.start.stoch}),
                 torch::cat({lstart.deter, b.start.deter})};
  learn::ActorRecord actor;  // the actor's distribution along the rollout, for the actor loss
  auto traj = b.rssm.imagine(both, [&](const torch::Tensor& f) { return ac_.act(f, actor); }, H);
  auto x = torch::cat({traj.feat.slice(0, 0, H), traj.action.slice(0, 1, H + 1)}, -1);
  auto reward = ensemble_->disagreement(x);  // [H, n + N]
  return ac_.update(traj.feat, reward, torch::Tensor(), &actor);
}

std::vector<double> Explorer::curiosity(learn::RssmImpl& rssm, const torch::Tensor& landmark_deters, int horizon) {
  torch::NoGradGuard ng;
  const int H = horizon;
  const std::int64_t N = landmark_deters.size(0);
  RssmState st = rssm.priorFromDeter(landmark_deters, true);
  auto traj = rssm.imagine(st, [&](const torch::Tensor& f) { return ac_.act(f); }, H);
  auto x = torch::cat({traj.feat.slice(0, 0, H), traj.action.slice(0, 1, H + 1)}, -1);
  auto ret = ac_.meanReturn(traj.feat, ensemble_->disagreement(x)).to(torch::kCPU).to(torch::kDouble);
  std::vector<double> c(ret.data_ptr<double>(), ret.data_ptr<double>() + N);
  double lo = *std::min_element(c.begin(), c.end()), sum = 0;
  for (double& v : c) sum += (v -= lo);
  if (!(sum > 0) || !std::isfinite(sum)) std::fill(c.begin(), c.end(), 1.0 / N);
  else for (double& v : c) v /= sum;
  return c;
}

void Explorer::save(learn::CheckpointWriter& w) const {
  w.module("ensemble", *ensemble_);
  w.optimizer("ensemble", *opt_);
  ac_.save(w);
}

void Explorer::load(learn::CheckpointReader& r) {
  r.module("ensemble", *ensemble_);
  r.optimizer("ensemble", *opt_);
  ac_.load(r);
}

}  // namespace drs::agent

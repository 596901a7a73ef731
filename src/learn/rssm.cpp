#include "dr_strategy/learn/rssm.hpp"

#include "dr_strategy/learn/random.hpp"

namespace drs::learn {

namespace F = torch::nn::functional;

RssmState RssmState::flattenBatch() const {
  auto f = [](const torch::Tensor& x) { return x.defined() ? x.flatten(0, 1) : x; };
  return {f(logits), f(stoch), f(deter)};
}

RssmState RssmState::at(int64_t t) const {
  auto f = [t](const torch::Tensor& x) { return x.defined() ? x.select(1, t) : x; };
  return {f(logits), f(stoch), f(deter)};
}

RssmImpl::RssmImpl(const RssmConfig& c, int action_dim, int embed_dim)
    : c_(c), action_dim_(action_dim), embed_dim_(embed_dim) {
  const int sc = c.stochDim(), params = c.stoch * c.paramsPer();
  img_in_ = register_module("img_in", torch::nn::Linear(sc + action_dim, c.hidden));
  cell_ = register_module("cell", GruCell(c.hidden, c.deter, c.update_bias));
  img_out_ = register_module("img_out", torch::nn::Linear(c.deter, c.hidden));
  img_dist_ = register_module("img_dist", torch::nn::Linear(c.hidden, params));
  obs_out_ = register_module("obs_out", torch::nn::Linear(c.deter + embed_dim, c.hidden));
  obs_dist_ = register_module("obs_dist", torch::nn::Linear(c.hidden, params));
}

RssmState RssmImpl::initial(int64_t n) const {
  auto opt = img_in_->weight.options().requires_grad(false);
  return {torch::zeros({n, c_.stoch, c_.paramsPer()}, opt), torch::zeros({n, c_.stoch, c_.stochPer()}, opt),
          torch::zeros({n, c_.deter}, opt)};
}

namespace {
constexpr double kMinStd = 0.1;  // DreamerV1's floor under the softplus
torch::Tensor gaussianStd(const torch::Tensor& params) {
  return F::softplus(params.select(-1, 1)) + kMinStd;
}
}  // namespace

torch::Tensor RssmImpl::sampleGaussian(const torch::Tensor& params, bool sample) {
  auto mean = params.select(-1, 0);
  if (!sample) return mean.unsqueeze(-1);
  return (mean + gaussianStd(params) * normalLike(mean)).unsqueeze(-1);
}

torch::Tensor RssmImpl::draw(const torch::Tensor& params, bool sample) const {
  return c_.discrete ? sampleStraightThrough(params, sample) : sampleGaussian(params, sample);
}

torch::Tensor RssmImpl::expected(const torch::Tensor& params) const {
  return c_.discrete ? torch::softmax(params, -1) : params.narrow(-1, 0, 1);
}

torch::Tensor RssmImpl::sampleStraightThrough(const torch::Tensor& logits, bool sample) {
  auto probs = torch::softmax(logits, -1);
  torch::Tensor idx;
  if (sample) {
    // Gumbel-max: argmax(logits + G) with G = -log(-log(U)) is a draw from softmax(logits).
    auto u = uniformLike(logits);
    idx = (logits.detach() - torch::log(-torch::log(u))).argmax(-1);
  } else {
    idx = logits.detach().argmax(-1);
  }
  auto onehot = oneHot(idx, logits.size(-1), logits.options());
  return onehot + probs - probs.detach();
}

RssmState RssmImpl::priorFromDeter(const torch::Tensor& deter, bool sample) {
  auto h = torch::elu(linear(deter, img_out_));
  auto shape = deter.sizes().vec();
  shape.back() = c_.stoch;
  shape.push_back(c_.paramsPer());
  auto logits = linear(h, img_dist_).view(shape);
  return {logits, draw(logits, sample), deter};
}

RssmState RssmImpl::imgStep(const RssmState& prev, const torch::Tensor& action, bool sample) {
  // img_in([stoch, action]) as two products, without concatenating the inputs.
  const int sc = c_.stochDim();
  const auto& w = img_in_->weight;
  auto x = torch::elu(learn::addmm(linear(action, w.narrow(1, sc, action_dim_), img_in_->bias),
                                   prev.stoch.flatten(-2), w.narrow(1, 0, sc).t()));
  auto deter = cell_->forward(x, prev.deter);
  return priorFromDeter(deter, sample);
}

RssmObservation RssmImpl::obsStep(const RssmState& prev, const torch::Tensor& action,
                                  const torch::Tensor& embed, const torch::Tensor& is_first,
                                  bool sample) {
  auto m = (1 - is_first).unsqueeze(-1);
  RssmState p{prev.logits, prev.stoch * m.unsqueeze(-1), prev.deter * m};
  RssmState prior = imgStep(p, action * m, sample);
  auto h = torch::elu(linear(torch::cat({prior.deter, embed}, -1), obs_out_));
  auto logits = linear(h, obs_dist_).view({-1, c_.stoch, c_.paramsPer()});
  return {{logits, draw(logits, sample), prior.deter}, prior};
}

RssmObservation RssmImpl::observe(const torch::Tensor& embed, const torch::Tensor& action,
                                  const torch::Tensor& is_first, const RssmState* start,
                                  bool sample) {
  const int64_t B = embed.size(0), T = embed.size(1);
  const int sc = c_.stochDim();
  // Project the per-step inputs (actions, embeddings) for all steps at once: the loop then does
  // only the recurrent matmuls. Same function as obsStep, without concatenations.
  auto w_in = img_in_->weight;
  auto w_stoch_t = w_in.narrow(1, 0, sc).t();
  auto pre_a = torch::matmul(action.transpose(0, 1), w_in.narrow(1, sc, action_dim_).t());  // [T,B,H]
  auto w_obs = obs_out_->weight;
  auto w_deter_t = w_obs.narrow(1, 0, c_.deter).t();
  auto pre_e = F::linear(embed.transpose(0, 1), w_obs.narrow(1, c_.deter, embed_dim_), obs_out_->bias);
  auto mask = (1 - is_first.transpose(0, 1).to(embed.scalar_type())).unsqueeze(-1);  // [T,B,1]
  auto gru_x_t = cell_->layer()->weight.narrow(1, 0, c_.hidden).t();
  auto gru_h_t = cell_->hiddenWeightT();  // once: a narrow per step costs a full-size gradient each

  RssmState state = start ? *start : initial(B);
  std::vector<torch::Tensor> post_logits, post_stoch, deters, prior_logits;
  post_logits.reserve(T);
  post_stoch.reserve(T);
  deters.reserve(T);
  prior_logits.reserve(T);
  // unbind, not [t]: the backward of T selects would add T full-size gradients (O(T^2) work);
  // unbind's backward stacks them once.
  const auto pre_a_t = pre_a.unbind(0), pre_e_t = pre_e.unbind(0), mask_t = mask.unbind(0);
  for (int64_t t = 0; t < T; ++t) {
    const auto& m = mask_t[t];
    auto x = torch::elu(torch::addmm(pre_a_t[t], state.stoch.flatten(1), w_stoch_t) * m + img_in_->bias);
    auto deter = cell_->forwardProjected(torch::matmul(x, gru_x_t), state.deter * m, gru_h_t);
    auto prior_h = torch::elu(img_out_->forward(deter));
    prior_logits.push_back(img_dist_->forward(prior_h).view({B, c_.stoch, c_.paramsPer()}));
    auto h = torch::elu(torch::addmm(pre_e_t[t], deter, w_deter_t));
    auto logits = obs_dist_->forward(h).view({B, c_.stoch, c_.paramsPer()});
    auto stoch = draw(logits, sample);
    post_logits.push_back(logits);
    post_stoch.push_back(stoch);
    deters.push_back(deter);
    state = {logits, stoch, deter};
  }
  RssmObservation out;
  out.post = {torch::stack(post_logits, 1), torch::stack(post_stoch, 1), torch::stack(deters, 1)};
  // The prior's stochastic sample is not needed for training and is not drawn here.
  out.prior = {torch::stack(prior_logits, 1), torch::Tensor(), out.post.deter};
  return out;
}

RssmState RssmImpl::imagineActions(const RssmState& start, const torch::Tensor& actions, bool sample) {
  std::vector<torch::Tensor> l, s, d;
  RssmState state = start;
  for (int64_t k = 0; k < actions.size(1); ++k) {
    state = imgStep(state, actions.select(1, k), sample);
    l.push_back(state.logits);
    s.push_back(state.stoch);
    d.push_back(state.deter);
  }
  return {torch::stack(l, 1), torch::stack(s, 1), torch::stack(d, 1)};
}

ImaginedTrajectory RssmImpl::imagine(const RssmState& start, const LatentPolicy& policy, int horizon, bool sample) {
  std::vector<torch::Tensor> l{start.logits}, s{start.stoch}, d{start.deter}, a;
  for (auto* v : {&l, &s, &d, &a}) v->reserve(horizon + 1);
  a.push_back(torch::zeros({start.deter.size(0), action_dim_}, start.deter.options()));
  RssmState state = start;
  for (int k = 0; k < horizon; ++k) {
    torch::Tensor f;
    {
      torch::NoGradGuard ng;  // the policy sees the feature detached: no graph for it per step
      f = feat(state);
    }
    auto action = policy(f);
    state = imgStep(state, action, sample);
    l.push_back(state.logits);
    s.push_back(state.stoch);
    d.push_back(state.deter);
    a.push_back(action);
  }
  ImaginedTrajectory out;
  out.state = {torch::stack(l, 0), torch::stack(s, 0), torch::stack(d, 0)};
  out.feat = feat(out.state);  // one concatenation for all steps, with the graph
  out.action = torch::stack(a, 0);
  return out;
}

torch::Tensor RssmImpl::feat(const RssmState& s) const {
  return torch::cat({s.stoch.flatten(-2), s.deter}, -1);
}

torch::Tensor RssmImpl::kl(const torch::Tensor& lhs_logits, const torch::Tensor& rhs_logits) {
  auto lp = torch::log_softmax(lhs_logits, -1);
  auto lq = torch::log_softmax(rhs_logits, -1);
  return (lp.exp() * (lp - lq)).sum(-1).sum(-1);
}

torch::Tensor RssmImpl::klGaussian(const torch::Tensor& lhs, const torch::Tensor& rhs) {
  auto m1 = lhs.select(-1, 0), s1 = gaussianStd(lhs), m2 = rhs.select(-1, 0), s2 = gaussianStd(rhs);
  auto v = (s1 / s2).square();
  return (0.5 * (v + ((m1 - m2) / s2).square() - 1.0 - v.log())).sum(-1);
}

KlTerms RssmImpl::klLoss(const RssmState& post, const RssmState& prior, const KlConfig& c, bool discrete) {
  // DreamerV2 with forward = false: lhs = post, rhs = prior, mix = 1 - balance.
  auto div = [discrete](const torch::Tensor& a, const torch::Tensor& b) {
    return discrete ? kl(a, b) : klGaussian(a, b);
  };
  auto value_lhs = div(post.logits, prior.logits.detach());  // trains the posterior
  auto value_rhs = div(post.logits.detach(), prior.logits);  // trains the prior
  const double mix = 1.0 - c.balance;
  torch::Tensor loss_lhs, loss_rhs;
  if (c.free_avg) {
    loss_lhs = value_lhs.mean().clamp_min(c.free);
    loss_rhs = value_rhs.mean().clamp_min(c.free);
  } else {
    loss_lhs = value_lhs.clamp_min(c.free).mean();
    loss_rhs = value_rhs.clamp_min(c.free).mean();
  }
  return {mix * loss_lhs + (1 - mix) * loss_rhs, value_lhs};
}

}  // namespace drs::learn

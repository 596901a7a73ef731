#include <gtest/gtest.h>

#include <cmath>

#include "dr_strategy/learn/rssm.hpp"
#include "dr_strategy/learn/world_model.hpp"
#include "test_util.hpp"

using namespace drs;
using namespace drs::learn;

namespace {
torch::Tensor logitsOf(std::vector<std::vector<double>> probs) {
  std::vector<torch::Tensor> rows;
  for (auto& p : probs) rows.push_back(torch::log(torch::tensor(p, torch::kFloat64)));
  return torch::stack(rows, 0);  // [S, C]
}

// A small RSSM: deter, hidden, stoch x classes latents, action_dim A, embedding E.
Rssm smallRssm(int deter, int hidden, int stoch, int classes, int A, int E, bool discrete = true) {
  RssmConfig rc;
  rc.deter = deter;
  rc.hidden = hidden;
  rc.stoch = stoch;
  rc.classes = classes;  // unused by Gaussian latents
  rc.discrete = discrete;
  return Rssm(rc, A, E);
}
}  // namespace

TEST(Rssm, KlMatchesHandComputedValue) {
  // One variable: KL([.75, .25] || [.5, .5]) = .75 ln 1.5 + .25 ln .5 = 0.130812035...
  auto post = logitsOf({{0.75, 0.25}}).unsqueeze(0);
  auto prior = logitsOf({{0.5, 0.5}}).unsqueeze(0);
  EXPECT_NEAR(RssmImpl::kl(post, prior).item<double>(), 0.75 * std::log(1.5) + 0.25 * std::log(0.5), 1e-12);
  // Two variables are summed: second KL([.9, .1] || [.2, .8]) = .9 ln 4.5 + .1 ln .125.
  auto post2 = logitsOf({{0.75, 0.25}, {0.9, 0.1}}).unsqueeze(0);
  auto prior2 = logitsOf({{0.5, 0.5}, {0.2, 0.8}}).unsqueeze(0);
  const double k2 = 0.75 * std::log(1.5) + 0.25 * std::log(0.5) + 0.9 * std::log(4.5) + 0.1 * std::log(0.125);
  EXPECT_NEAR(RssmImpl::kl(post2, prior2).item<double>(), k2, 1e-12);
}

TEST(Rssm, FreeNatsAndBalanceArithmetic) {
  // Two [B=1, T=2] states: KL values a = 0.130812 (below 1 nat) and b = 1.3379 (above).
  auto p1 = logitsOf({{0.75, 0.25}}), q1 = logitsOf({{0.5, 0.5}});
  auto p2 = logitsOf({{0.99, 0.01}}), q2 = logitsOf({{0.2, 0.8}});
  const double a = 0.75 * std::log(1.5) + 0.25 * std::log(0.5);
  const double b = 0.99 * std::log(0.99 / 0.2) + 0.01 * std::log(0.01 / 0.8);
  auto post_logits = torch::stack({p1, p2}, 0).unsqueeze(0).requires_grad_(true);   // [1, 2, 1, 2]
  auto prior_logits = torch::stack({q1, q2}, 0).unsqueeze(0).requires_grad_(true);
  RssmState post{post_logits, torch::Tensor(), torch::Tensor()};
  RssmState prior{prior_logits, torch::Tensor(), torch::Tensor()};
  KlConfig c;  // free 1.0, balance 0.8, free_avg
  auto t = RssmImpl::klLoss(post, prior, c);
  EXPECT_NEAR(t.loss.item<double>(), std::max((a + b) / 2, 1.0), 1e-9);  // mean 0.734 -> 1.0
  EXPECT_NEAR(t.value[0][0].item<double>(), a, 1e-9);
  EXPECT_NEAR(t.value[0][1].item<double>(), b, 1e-9);
  // Below the free nats the loss is constant: no gradient at all.
  t.loss.backward();
  EXPECT_EQ(post_logits.grad().abs().sum().item<double>(), 0.0);
  EXPECT_EQ(prior_logits.grad().abs().sum().item<double>(), 0.0);

  // Per-element free nats: mean(max(a, 1), max(b, 1)) = (1 + b) / 2.
  c.free_avg = false;
  EXPECT_NEAR(RssmImpl::klLoss(post, prior, c).loss.item<double>(), (1.0 + b) / 2, 1e-9);

  // Balance: with free 0 the prior gets 0.8 and the posterior 0.2 of the plain KL gradient.
  c.free_avg = true;
  c.free = 0.0;
  post_logits.mutable_grad() = torch::Tensor();
  prior_logits.mutable_grad() = torch::Tensor();
  RssmImpl::klLoss(post, prior, c).loss.backward();
  auto gp = post_logits.grad().clone(), gq = prior_logits.grad().clone();
  auto pl = post_logits.detach().clone().requires_grad_(true);
  auto ql = prior_logits.detach().clone().requires_grad_(true);
  RssmImpl::kl(pl, ql).mean().backward();
  EXPECT_TRUE(torch::allclose(gp, 0.2 * pl.grad(), 1e-9, 1e-12));
  EXPECT_TRUE(torch::allclose(gq, 0.8 * ql.grad(), 1e-9, 1e-12));
}

TEST(Rssm, StraightThroughSampleIsOneHotAndPassesGradients) {
  torch::manual_seed(1);
  auto logits = torch::randn({64, 4, 5}).requires_grad_(true);
  auto s = RssmImpl::sampleStraightThrough(logits, true);
  // Forward: exactly one-hot (up to float rounding of + probs - probs).
  EXPECT_TRUE(torch::allclose(s.sum(-1), torch::ones({64, 4}), 0, 1e-6));
  EXPECT_TRUE(torch::allclose(s.detach().round(), s.detach(), 0, 1e-6));
  // Backward: the gradient of sum(w * s) equals that through softmax(logits).
  auto w = torch::randn({64, 4, 5});
  (s * w).sum().backward();
  auto l2 = logits.detach().clone().requires_grad_(true);
  (torch::softmax(l2, -1) * w).sum().backward();
  EXPECT_GT(logits.grad().abs().sum().item<double>(), 0.0);
  EXPECT_TRUE(torch::allclose(logits.grad(), l2.grad(), 1e-5, 1e-6));
}

TEST(Rssm, SamplesFollowTheCategoricalProbabilities) {
  torch::manual_seed(2);
  auto probs = torch::tensor({0.1, 0.2, 0.3, 0.4});
  auto logits = torch::log(probs).expand({20000, 1, 4}).contiguous();
  auto freq = RssmImpl::sampleStraightThrough(logits, true).detach().mean(std::vector<int64_t>{0, 1});
  EXPECT_TRUE(torch::allclose(freq, probs, 0, 0.015)) << freq;
  auto mode = RssmImpl::sampleStraightThrough(logits, false).detach()[0][0];
  EXPECT_EQ(mode.argmax().item<int64_t>(), 3);
}

TEST(Rssm, ShapesOfObserveImagineAndSteps) {
  torch::manual_seed(3);
  Rssm rssm = smallRssm(20, 12, 4, 5, 3, 7);
  const int B = 2, T = 6;
  auto obs = rssm->observe(torch::randn({B, T, 7}), torch::randn({B, T, 3}), torch::zeros({B, T}));
  EXPECT_EQ(obs.post.logits.sizes(), (std::vector<int64_t>{B, T, 4, 5}));
  EXPECT_EQ(obs.post.stoch.sizes(), (std::vector<int64_t>{B, T, 4, 5}));
  EXPECT_EQ(obs.post.deter.sizes(), (std::vector<int64_t>{B, T, 20}));
  EXPECT_EQ(obs.prior.logits.sizes(), (std::vector<int64_t>{B, T, 4, 5}));
  EXPECT_EQ(obs.post.logits.scalar_type(), torch::kFloat32);
  EXPECT_EQ(rssm->feat(obs.post).sizes(), (std::vector<int64_t>{B, T, 4 * 5 + 20}));
  auto traj = rssm->imagine(obs.post.at(T - 1), [](const torch::Tensor& f) {
    return torch::tanh(f.narrow(-1, 0, 3));
  }, 5);
  EXPECT_EQ(traj.feat.sizes(), (std::vector<int64_t>{6, B, 40}));
  EXPECT_EQ(traj.action.sizes(), (std::vector<int64_t>{6, B, 3}));
  EXPECT_EQ(traj.state.deter.sizes(), (std::vector<int64_t>{6, B, 20}));
  auto open = rssm->imagineActions(obs.post.at(T - 1), torch::randn({B, 4, 3}));
  EXPECT_EQ(open.deter.sizes(), (std::vector<int64_t>{B, 4, 20}));
}

TEST(Rssm, ImagineWithoutSamplingIsTheModesOpenLoopRollout) {
  // imagine(sample = false) follows the latent's mode: the same rollout every time, and the one
  // imagineActions(sample = false) gives for the actions it took; with sampling, rollouts differ.
  torch::manual_seed(5);
  Rssm rssm = smallRssm(16, 10, 4, 6, 2, 5);
  torch::NoGradGuard ng;
  auto start = rssm->observe(torch::randn({3, 4, 5}), torch::randn({3, 4, 2}), torch::zeros({3, 4})).post.at(3);
  auto policy = [](const torch::Tensor& f) { return torch::tanh(f.narrow(-1, 0, 2) * 3.0); };
  auto a = rssm->imagine(start, policy, 6, /*sample=*/false), b = rssm->imagine(start, policy, 6, false);
  EXPECT_TRUE(torch::equal(a.state.deter, b.state.deter));
  auto open = rssm->imagineActions(start, a.action.slice(0, 1).transpose(0, 1), /*sample=*/false);
  EXPECT_TRUE(torch::allclose(open.deter.transpose(0, 1), a.state.deter.slice(0, 1), 1e-5, 1e-6));
  auto c = rssm->imagine(start, policy, 6), d = rssm->imagine(start, policy, 6);
  EXPECT_FALSE(torch::equal(c.state.stoch, d.state.stoch));
}

TEST(Rssm, FastObserveMatchesStepwiseObsStep) {
  // observe() precomputes input projections; it must equal obsStep() applied step by step.
  torch::manual_seed(4);
  Rssm rssm = smallRssm(16, 10, 3, 4, 2, 6);
  const int B = 3, T = 5;
  auto embed = torch::randn({B, T, 6}), action = torch::randn({B, T, 2});
  auto first = torch::zeros({B, T});
  first[1][2] = 1;  // a reset in the middle of sequence 1
  auto obs = rssm->observe(embed, action, first, nullptr, /*sample=*/false);
  RssmState s = rssm->initial(B);
  for (int t = 0; t < T; ++t) {
    auto step = rssm->obsStep(s, action.select(1, t), embed.select(1, t), first.select(1, t), false);
    EXPECT_TRUE(torch::allclose(step.post.logits, obs.post.logits.select(1, t), 1e-5, 1e-5)) << t;
    EXPECT_TRUE(torch::allclose(step.prior.logits, obs.prior.logits.select(1, t), 1e-5, 1e-5)) << t;
    EXPECT_TRUE(torch::allclose(step.post.deter, obs.post.deter.select(1, t), 1e-5, 1e-5)) << t;
    s = step.post;
  }
  // is_first resets: sequence 1 from t = 2 equals a fresh sequence started there.
  auto fresh_first = torch::zeros({1, 3});
  fresh_first[0][0] = 1;
  auto fresh = rssm->observe(embed.narrow(1, 2, 3).narrow(0, 1, 1), action.narrow(1, 2, 3).narrow(0, 1, 1),
                             fresh_first, nullptr, false);
  EXPECT_TRUE(torch::allclose(fresh.post.deter[0], obs.post.deter[1].narrow(0, 2, 3), 1e-5, 1e-5));
}

TEST(Rssm, GaussianLatentsHaveTheirShapesKlAndReparameterisedSamples) {
  // KL(N(1, 0.5^2) || N(0, 1^2)) = ln(1 / 0.5) + (0.25 + 1) / 2 - 0.5, summed over variables.
  auto raw = [](double std) { return std::log(std::exp(std - 0.1) - 1.0); };  // softplus^-1(std - 0.1)
  auto lhs = torch::tensor({1.0, raw(0.5), 0.0, raw(1.0)}, torch::kFloat64).view({1, 2, 2});
  auto rhs = torch::tensor({0.0, raw(1.0), 0.0, raw(1.0)}, torch::kFloat64).view({1, 2, 2});
  EXPECT_NEAR(RssmImpl::klGaussian(lhs, rhs).item<double>(), std::log(2.0) + 1.25 / 2 - 0.5, 1e-9);
  EXPECT_NEAR(RssmImpl::klGaussian(rhs, rhs).item<double>(), 0.0, 1e-12);

  torch::manual_seed(5);
  auto params = torch::tensor({2.0, raw(0.5)}, torch::kFloat64).view({1, 1, 2}).expand({20000, 1, 2}).clone();
  params.requires_grad_(true);
  auto s = RssmImpl::sampleGaussian(params, true);
  EXPECT_EQ(s.sizes(), (std::vector<int64_t>{20000, 1, 1}));
  EXPECT_NEAR(s.mean().item<double>(), 2.0, 0.02);
  EXPECT_NEAR(s.std().item<double>(), 0.5, 0.02);
  s.sum().backward();  // reparameterised: the mean gets a gradient of one per sample
  EXPECT_NEAR(params.grad().select(-1, 0).mean().item<double>(), 1.0, 1e-9);
  EXPECT_TRUE(torch::equal(RssmImpl::sampleGaussian(params, false).squeeze(-1), params.select(-1, 0)));

  Rssm rssm = smallRssm(20, 12, 6, 5, 3, 7, /*discrete=*/false);
  const int B = 2, T = 4;
  auto obs = rssm->observe(torch::randn({B, T, 7}), torch::randn({B, T, 3}), torch::zeros({B, T}));
  EXPECT_EQ(obs.post.logits.sizes(), (std::vector<int64_t>{B, T, 6, 2}));
  EXPECT_EQ(obs.post.stoch.sizes(), (std::vector<int64_t>{B, T, 6, 1}));
  EXPECT_EQ(rssm->feat(obs.post).sizes(), (std::vector<int64_t>{B, T, 6 + 20}));
  auto open = rssm->imagineActions(obs.post.at(T - 1), torch::randn({B, 3, 3}));
  EXPECT_EQ(open.stoch.sizes(), (std::vector<int64_t>{B, 3, 6, 1}));
  KlConfig kc;
  auto kl = RssmImpl::klLoss(obs.post, obs.prior, kc, false);
  EXPECT_EQ(kl.value.sizes(), (std::vector<int64_t>{B, T}));
  EXPECT_GT(kl.value.min().item<double>(), 0.0);
}

TEST(Sampling, OneHotByScatterIsTorchsOneHot) {
  auto idx = torch::randint(7, {4, 3, 5}, torch::kInt64);
  auto want = torch::nn::functional::one_hot(idx, 7).to(torch::kFloat);
  EXPECT_TRUE(torch::equal(oneHot(idx, 7, torch::kFloat), want));
  // The straight-through sample: its value is the one-hot of the argmax; its gradient the softmax's.
  auto logits = torch::randn({6, 4, 7}).requires_grad_(true);
  auto s = RssmImpl::sampleStraightThrough(logits, false);
  auto probs = torch::softmax(logits, -1);
  auto ref = torch::nn::functional::one_hot(logits.argmax(-1), 7).to(torch::kFloat) + probs - probs.detach();
  EXPECT_TRUE(torch::equal(s, ref));
  auto w = torch::randn({6, 4, 7});
  auto g = torch::autograd::grad({(s * w).sum()}, {logits})[0];
  auto g_ref = torch::autograd::grad({(ref * w).sum()}, {logits})[0];
  EXPECT_TRUE(torch::allclose(g, g_ref));
}

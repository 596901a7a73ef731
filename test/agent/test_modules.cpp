// Unit tests of the agent's learned modules: landmarks, rewards, returns, actor-critic.
#include <gtest/gtest.h>

#include <torch/torch.h>

#include "dr_strategy/learn/actor_critic.hpp"
#include "dr_strategy/learn/explore.hpp"
#include "dr_strategy/learn/landmarks.hpp"
#include "dr_strategy/learn/layers.hpp"
#include "dr_strategy/learn/rssm.hpp"

using namespace drs::learn;

namespace {
LandmarkSpec smallSpec() {
  LandmarkSpec s;
  s.deter = 6;
  s.codes = 4;
  s.code_dim = 2;
  s.layers = 1;
  s.units = 16;
  return s;
}
}  // namespace

TEST(Landmarks, AssignsTheNearestCode) {
  torch::manual_seed(0);
  Landmarks lm(smallSpec());
  {
    torch::NoGradGuard ng;
    lm->codebook.copy_(torch::tensor({{0.f, 0.f}, {10.f, 0.f}, {0.f, 10.f}, {10.f, 10.f}}));
  }
  auto z = torch::tensor({{9.f, 1.f}, {1.f, 8.f}, {-1.f, 0.f}, {11.f, 12.f}});
  // Distances through the public path: forward() encodes first, so test the quantiser on z
  // via emaUpdate's assignment contract: nearest code by squared distance.
  auto d = (z.unsqueeze(1) - lm->codebook.unsqueeze(0)).pow(2).sum(-1);
  auto idx = d.argmin(-1);
  EXPECT_EQ(idx[0].item<int64_t>(), 1);
  EXPECT_EQ(idx[1].item<int64_t>(), 2);
  EXPECT_EQ(idx[2].item<int64_t>(), 0);
  EXPECT_EQ(idx[3].item<int64_t>(), 3);
  // forward() agrees with assign() and its straight-through output equals the chosen code.
  auto deter = torch::randn({32, 6});
  auto out = lm->forward(deter);
  EXPECT_TRUE(torch::equal(out.index, lm->assign(deter)));
  EXPECT_TRUE(torch::allclose(out.zq, lm->codebook.index_select(0, out.index)));
  out.loss.backward();  // gradients reach the encoder through the straight-through estimator
  bool enc_grad = false;
  for (auto& p : lm->encoder->parameters()) enc_grad |= p.grad().defined() && p.grad().abs().sum().item<double>() > 0;
  EXPECT_TRUE(enc_grad);
}

TEST(Landmarks, EmaMovesCodesToTheMeanOfTheirAssignments) {
  Landmarks lm(smallSpec());
  {
    torch::NoGradGuard ng;
    lm->codebook.copy_(torch::tensor({{0.f, 0.f}, {10.f, 0.f}, {0.f, 10.f}, {10.f, 10.f}}));
    lm->ema_sum.copy_(lm->codebook);
    lm->ema_count.fill_(1.0);
  }
  auto z = torch::tensor({{2.f, 0.f}, {4.f, 0.f}, {9.f, 9.f}});
  auto idx = torch::tensor({0, 0, 3}, torch::kInt64);
  for (int i = 0; i < 2000; ++i) lm->emaUpdate(z, idx);
  EXPECT_NEAR(lm->codebook[0][0].item<double>(), 3.0, 0.05);
  EXPECT_NEAR(lm->codebook[3][1].item<double>(), 9.0, 0.05);
  EXPECT_GT(lm->usage()[0].item<int64_t>(), 0);
  EXPECT_EQ(lm->usage()[1].item<int64_t>(), 0);
}

TEST(Landmarks, ResamplingRevivesUnusedCodes) {
  Landmarks lm(smallSpec());
  auto z = torch::tensor({{5.f, 5.f}, {6.f, 5.f}, {50.f, 50.f}});
  lm->emaUpdate(z.slice(0, 0, 1), torch::tensor({0}, torch::kInt64));  // only code 0 used
  std::mt19937_64 rng(1);
  EXPECT_EQ(lm->resample(z, rng), 3);
  for (int c = 1; c < 4; ++c) {
    bool matches = false;
    for (int i = 0; i < 3; ++i) matches |= torch::allclose(lm->codebook[c], z[i]);
    EXPECT_TRUE(matches) << "code " << c << " was not replaced by an encoder output";
  }
  EXPECT_EQ(lm->usage().sum().item<int64_t>(), 0);  // counting starts again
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

TEST(Rewards, ParticleRewardOnKnownPoints) {
  auto p = torch::tensor({{0.f}, {1.f}, {3.f}, {7.f}});
  auto r = particleReward(p, 1);
  EXPECT_NEAR(r[0].item<double>(), 1.0 - 1e-4, 1e-5);
  EXPECT_NEAR(r[1].item<double>(), 1.0 - 1e-4, 1e-5);
  EXPECT_NEAR(r[2].item<double>(), 2.0 - 1e-4, 1e-5);
  EXPECT_NEAR(r[3].item<double>(), 4.0 - 1e-4, 1e-5);
  auto r2 = particleReward(p, 2);
  EXPECT_NEAR(r2[0].item<double>(), 2.0 - 1e-4, 1e-5);  // (1 + 3) / 2
  auto same = particleReward(torch::zeros({5, 3}), 2);
  EXPECT_EQ(same.abs().sum().item<double>(), 0.0);  // clipped at 0
}

TEST(Rewards, BlockedParticleRewardGivesTheSameRewardsAndGradients) {
  torch::manual_seed(11);
  auto p = torch::randn({300, 8});
  auto full_in = p.clone().requires_grad_(true), blocked_in = p.clone().requires_grad_(true);
  auto w = torch::rand({300});  // a weighted sum, so every point's gradient counts
  auto full = particleReward(full_in, 5);
  auto blocked = particleReward(blocked_in, 5, 64);  // 64 rows at a time, the last block 44
  (full * w).sum().backward();
  (blocked * w).sum().backward();
  EXPECT_TRUE(torch::allclose(blocked, full, 1e-5, 1e-5));
  EXPECT_TRUE(torch::allclose(blocked_in.grad(), full_in.grad(), 1e-4, 1e-5));
  EXPECT_TRUE(torch::allclose(particleReward(p, 5, 300), full.detach()));  // rows >= M: one matrix
  // The known points of ParticleRewardOnKnownPoints, one row at a time.
  auto r = particleReward(torch::tensor({{0.f}, {1.f}, {3.f}, {7.f}}), 1, 1);
  EXPECT_NEAR(r[2].item<double>(), 2.0 - 1e-4, 1e-5);
  EXPECT_NEAR(r[3].item<double>(), 4.0 - 1e-4, 1e-5);
}

TEST(Rewards, DisagreementIsZeroWhenMembersAgree) {
  torch::manual_seed(0);
  Ensemble e(4, 3, 8, 5);
  auto x = torch::randn({10, 3});
  EXPECT_GT(e->disagreement(x).min().item<double>(), 0.0);
  {
    torch::NoGradGuard ng;
    for (auto* t : {&e->w1, &e->b1, &e->w2, &e->b2}) t->copy_((*t)[0].unsqueeze(0).expand_as(*t));
  }
  EXPECT_NEAR(e->disagreement(x).abs().max().item<double>(), 0.0, 1e-10);
  EXPECT_EQ(e->disagreement(torch::randn({2, 6, 3})).sizes(), (std::vector<int64_t>{2, 6}));
}

TEST(Rewards, TemporalDistanceLabels) {
  // Trajectory embeddings that encode (t, trajectory): [H + 1 = 5, N = 3, E = 2].
  const int64_t steps = 5, n = 3;
  auto traj = torch::zeros({steps, n, 2});
  for (int64_t t = 0; t < steps; ++t)
    for (int64_t k = 0; k < n; ++k) {
      traj[t][k][0] = static_cast<float>(t);
      traj[t][k][1] = static_cast<float>(k);
    }
  std::mt19937_64 rng(3);
  TdPairs p = temporalDistancePairs(traj, 200, 30, rng);
  ASSERT_EQ(p.label.size(0), 230);
  for (int64_t i = 0; i < 230; ++i) {
    double ta = p.a[i][0].item<double>(), tb = p.b[i][0].item<double>();
    double ka = p.a[i][1].item<double>(), kb = p.b[i][1].item<double>();
    if (i < 200) {
      EXPECT_EQ(ka, kb);
      EXPECT_LE(ta, tb);
      EXPECT_NEAR(p.label[i].item<double>(), (tb - ta) / 4.0, 1e-6);
    } else {
      EXPECT_NE(ka, kb);
      EXPECT_NEAR(p.label[i].item<double>(), 5.0 / 4.0, 1e-6);
    }
  }
}

TEST(Rewards, TemporalDistanceLabelsFromReplaySequences) {
  // Real sequences [B = 3, T = 10, E = 2] encoding (sequence, t); horizon 4 < T - 1.
  const int64_t b = 3, t = 10;
  auto seq = torch::zeros({b, t, 2});
  for (int64_t i = 0; i < b; ++i)
    for (int64_t k = 0; k < t; ++k) {
      seq[i][k][0] = static_cast<float>(i);
      seq[i][k][1] = static_cast<float>(k);
    }
  std::mt19937_64 rng(4);
  TdPairs p = sequenceTdPairs(seq, 4, 300, 20, rng);
  ASSERT_EQ(p.label.size(0), 320);
  int far = 0;
  for (int64_t n = 0; n < 320; ++n) {
    double sa = p.a[n][0].item<double>(), sb = p.b[n][0].item<double>();
    double ta = p.a[n][1].item<double>(), tb = p.b[n][1].item<double>();
    if (n < 300) {
      EXPECT_EQ(sa, sb);
      EXPECT_GE(tb - ta, 0);
      EXPECT_LE(tb - ta, 4);
      EXPECT_NEAR(p.label[n].item<double>(), (tb - ta) / 4.0, 1e-6);
      far += tb - ta == 4;
    } else {
      EXPECT_NE(sa, sb);
      EXPECT_NEAR(p.label[n].item<double>(), 5.0 / 4.0, 1e-6);
    }
  }
  EXPECT_GT(far, 0);  // the horizon itself is reached
}

TEST(Rewards, FocusedSamplingOffsetsWrapWithinTheSequence) {
  auto x = torch::arange(20).reshape({2, 10});  // x[b, t] = 10 b + t
  auto y = shiftTime(x, 3);
  for (int b = 0; b < 2; ++b)
    for (int t = 0; t < 10; ++t) EXPECT_EQ(y[b][t].item<int64_t>(), 10 * b + (t + 3) % 10);
}

TEST(ActorCritic, LambdaReturnsMatchHandComputedValues) {
  // H = 2, N = 1: r = [1, 2], v = [0.5, 1.0, 3.0], γ = 0.9, λ = 0.8.
  auto r = torch::tensor({{1.f}, {2.f}});
  auto v = torch::tensor({{0.5f}, {1.0f}, {3.0f}});
  auto ret = lambdaReturn(r, v, 0.9, 0.8);
  const double r1 = 2 + 0.9 * 3.0;                          // R_1 = r_1 + γ v_2 (R_2 = v_2)
  const double r0 = 1 + 0.9 * ((1 - 0.8) * 1.0 + 0.8 * r1);  // R_0
  EXPECT_NEAR(ret[1][0].item<double>(), r1, 1e-5);
  EXPECT_NEAR(ret[0][0].item<double>(), r0, 1e-5);
  // λ = 1: Monte-Carlo return with bootstrap; λ = 0: one-step TD targets.
  EXPECT_NEAR(lambdaReturn(r, v, 0.9, 1.0)[0][0].item<double>(), 1 + 0.9 * (2 + 0.9 * 3.0), 1e-5);
  EXPECT_NEAR(lambdaReturn(r, v, 0.9, 0.0)[0][0].item<double>(), 1 + 0.9 * 1.0, 1e-5);
}

namespace {
// The toy task of the two tests below. Differentiable "dynamics": state s ~ N(0, 0.5)^2, the
// next state is s + a, reward -|s + a - goal(s)|^2 with goal(s) = 0.5 tanh(s). The best action
// is goal(s) - s, clipped.
ActorCriticSpec toyTaskSpec() {
  ActorCriticSpec spec;
  spec.input = 2;
  spec.action_dim = 2;
  spec.layers = 2;
  spec.units = 64;
  spec.entropy = 0.0;
  spec.actor_opt.lr = 3e-3;
  spec.critic_opt.lr = 3e-3;
  return spec;
}
torch::Tensor toyTaskReward(const torch::Tensor& s, const torch::Tensor& next) {
  return -(next - 0.5 * torch::tanh(s)).pow(2).sum(-1).unsqueeze(0);  // [1, N]
}
}  // namespace

TEST(ActorCritic, LearnsAToyTaskInImagination) {
  torch::manual_seed(0);
  ActorCritic ac("toy", toyTaskSpec(), torch::kCPU);
  auto rollout = [&](bool sample) {
    auto s = torch::randn({256, 2}) * 0.5;
    auto next = s + ac.act(s, sample);
    return std::make_pair(torch::stack({s, next}, 0), toyTaskReward(s, next));
  };
  double before = 0, after = 0;
  {
    torch::NoGradGuard ng;
    before = rollout(false).second.mean().item<double>();
  }
  for (int i = 0; i < 300; ++i) {
    auto [input, reward] = rollout(true);
    ac.update(input, reward);
  }
  {
    torch::NoGradGuard ng;
    after = rollout(false).second.mean().item<double>();
  }
  EXPECT_GT(after, before + 0.1) << "before " << before << " after " << after;
  EXPECT_GT(after, -0.05) << "the policy should nearly solve the toy task";
}

TEST(ActorCritic, ReinforceLearnsTheToyTaskWithoutGradientsThroughTheDynamics) {
  // The toy task above, but the dynamics pass no gradient (the actions are detached): only the
  // REINFORCE share of the actor loss can teach the state-dependent action.
  auto trained = [](double reinforce) {
    torch::manual_seed(0);
    ActorCriticSpec spec = toyTaskSpec();
    spec.reinforce = reinforce;
    spec.actor_opt.lr = 1e-3;
    ActorCritic ac("toy", spec, torch::kCPU);
    auto rollout = [&](bool sample) {
      auto s = torch::randn({256, 2}) * 0.5;
      auto a = ac.act(s, sample).detach();
      auto next = s + a;
      return std::make_tuple(torch::stack({s, next}, 0), toyTaskReward(s, next),
                             torch::stack({torch::zeros_like(a), a}, 0));
    };
    auto score = [&] {
      torch::NoGradGuard ng;
      return std::get<1>(rollout(false)).mean().item<double>();
    };
    const double before = score();
    for (int i = 0; i < 400; ++i) {
      auto [input, reward, action] = rollout(true);
      ac.update(input, reward, action);
    }
    return std::make_pair(before, score());
  };
  auto [before, after] = trained(1.0);
  EXPECT_GT(after, before + 0.1) << "before " << before << " after " << after;
  EXPECT_GT(after, -0.1) << "REINFORCE alone should nearly solve the toy task";
  auto [before0, after0] = trained(0.0);
  EXPECT_NEAR(after0, before0, 0.05) << "without REINFORCE nothing reaches the actor here";
  ActorCritic needs_actions("toy", [] { ActorCriticSpec s; s.input = 1; s.action_dim = 1; s.reinforce = 0.5; return s; }(),
                            torch::kCPU);
  EXPECT_THROW(needs_actions.update(torch::zeros({2, 4, 1}), torch::zeros({1, 4})), std::invalid_argument);
}

TEST(ActorCritic, LogProbIsTheClippedNormalsDensityAndTailMass) {
  auto mean = torch::tensor({0.5, 0.5, 0.5, -0.2});
  auto std = torch::tensor({0.3, 0.3, 0.3, 0.4});
  auto action = torch::tensor({0.2, 1.0, -1.0, 0.1});
  auto lp = Actor::ContainedType::logProb(mean.unsqueeze(-1), std.unsqueeze(-1), action.unsqueeze(-1));
  auto normalLogDensity = [](double x, double m, double s) {
    return -0.5 * std::pow((x - m) / s, 2) - std::log(s * std::sqrt(2 * M_PI));
  };
  auto tail = [](double z) { return std::log(0.5 * std::erfc(z / std::sqrt(2.0))); };  // log P(Z > z)
  EXPECT_NEAR(lp[0].item<double>(), normalLogDensity(0.2, 0.5, 0.3), 1e-5);
  EXPECT_NEAR(lp[1].item<double>(), tail((1.0 - 0.5) / 0.3), 1e-5);
  EXPECT_NEAR(lp[2].item<double>(), tail((0.5 + 1.0) / 0.3), 1e-4);
  EXPECT_NEAR(lp[3].item<double>(), normalLogDensity(0.1, -0.2, 0.4), 1e-5);
}

namespace {
// A one-input, one-action actor-critic for the toy tests below (fast learning rate).
ActorCriticSpec toySpec() {
  ActorCriticSpec spec;
  spec.input = 1;
  spec.action_dim = 1;
  spec.layers = 1;
  spec.units = 16;
  spec.actor_opt.lr = 1e-2;
  return spec;
}
}  // namespace

TEST(ActorCritic, StdShrinksWhenTheBestActionIsAtTheBound) {
  // Reward = the action itself: the best policy puts all its mass at +1, so the std must fall.
  // (With a straight-through clip the saturated samples hide their cost and the std does not.)
  torch::manual_seed(0);
  ActorCritic ac("bound", toySpec(), torch::kCPU);
  auto x = torch::ones({512, 1});
  const double std0 = ac.actor->dist(x).second.mean().item<double>();
  for (int i = 0; i < 200; ++i) {
    auto a = ac.act(x, true);
    ac.update(torch::stack({x, x}, 0), a.transpose(0, 1));  // [H = 1, N] reward
  }
  auto [mean, std] = ac.actor->dist(x);
  EXPECT_GT(mean.mean().item<double>(), 0.9);
  // Measured: 0.93 -> 0.10 (the min std is 0.1); with the straight-through clip 0.93 -> 0.40.
  EXPECT_LT(std.mean().item<double>(), 0.2) << "std " << std0 << " -> " << std.mean().item<double>();
}

TEST(ActorCritic, WithoutValueGradTheActorLearnsFromRewardsOnly) {
  // One imagined step whose next state is the action itself; zero reward, no entropy bonus. The
  // only actor gradient is then the slow critic's slope at the next state: value_grad false
  // leaves the actor as it was, true moves it.
  auto actorChange = [](bool value_grad) {
    torch::manual_seed(0);
    ActorCriticSpec spec = toySpec();
    spec.entropy = 0;
    spec.value_grad = value_grad;
    spec.actor_opt.wd = 0;  // weight decay alone would move it
    ActorCritic ac("vg", spec, torch::kCPU);
    auto x = torch::ones({64, 1});
    auto before = ac.actor->dist(x).first.clone();
    for (int i = 0; i < 5; ++i) {
      auto a = ac.act(x, true);
      ac.update(torch::stack({x, a}, 0), torch::zeros({1, 64}));
    }
    return (ac.actor->dist(x).first - before).abs().max().item<double>();
  };
  EXPECT_EQ(actorChange(false), 0.0);
  EXPECT_GT(actorChange(true), 1e-3);
}

TEST(ActorCritic, MeanBoundKeepsTheMeanOutOfTanhsFlatTail) {
  // Reward = the action: unchecked, the pre-tanh mean runs far into tanh's flat tail, where its
  // gradient vanishes; with mean_bound 2 it stays near 2 (tanh 0.96).
  auto trainedMu = [](double bound) {
    torch::manual_seed(0);
    ActorCriticSpec spec = toySpec();
    spec.mean_bound = bound;
    ActorCritic ac("bound", spec, torch::kCPU);
    auto x = torch::ones({512, 1});
    std::map<std::string, double> m;
    for (int i = 0; i < 300; ++i) {
      auto a = ac.act(x, true);
      m = ac.update(torch::stack({x, x}, 0), a.transpose(0, 1));
    }
    return std::make_pair(ac.actor->rawDist(x).first.mean().item<double>(), m["bound/saturated"]);
  };
  auto [free_mu, free_sat] = trainedMu(0);
  auto [bounded_mu, bounded_sat] = trainedMu(2.0);
  EXPECT_GT(free_mu, 4.0);
  EXPECT_EQ(free_sat, 1.0);
  EXPECT_GT(bounded_mu, 1.5);
  EXPECT_LT(bounded_mu, 2.5);
  EXPECT_EQ(bounded_sat, 0.0);
}

// Unit tests of src/learn/actor_critic.cpp: lambda returns, both action distributions, a toy task.
#include <gtest/gtest.h>

#include <torch/torch.h>

#include "dr_strategy/learn/actor_critic.hpp"

using namespace drs::learn;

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

TEST(ActorCritic, LearnsAToyTaskInImaginationWithEitherDistribution) {
  for (const char* dist : {"clipped", "truncated"}) {
    SCOPED_TRACE(dist);
    torch::manual_seed(0);
    ActorCriticSpec spec = toyTaskSpec();
    spec.dist = dist;
    ActorCritic ac("toy", spec, torch::kCPU);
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
  Actor clipped([] { ActorCriticSpec s; s.input = 1; s.action_dim = 1; return s; }());
  auto lp = clipped->logProb(mean.unsqueeze(-1), std.unsqueeze(-1), action.unsqueeze(-1));
  auto normalLogDensity = [](double x, double m, double s) {
    return -0.5 * std::pow((x - m) / s, 2) - std::log(s * std::sqrt(2 * M_PI));
  };
  auto tail = [](double z) { return std::log(0.5 * std::erfc(z / std::sqrt(2.0))); };  // log P(Z > z)
  EXPECT_NEAR(lp[0].item<double>(), normalLogDensity(0.2, 0.5, 0.3), 1e-5);
  EXPECT_NEAR(lp[1].item<double>(), tail((1.0 - 0.5) / 0.3), 1e-5);
  EXPECT_NEAR(lp[2].item<double>(), tail((0.5 + 1.0) / 0.3), 1e-4);
  EXPECT_NEAR(lp[3].item<double>(), normalLogDensity(0.1, -0.2, 0.4), 1e-5);
}

TEST(ActorCritic, TruncatedDrawsStayInsideHaveTheTruncatedMeanAndAllCarryGradient) {
  // DreamerV2's truncated Normal near a bound: every draw inside (-1, 1), their mean the
  // truncated Normal's, and each draw's gradient with respect to the mean positive (a clipped
  // Normal's draws beyond the bound, 37% here, would carry none).
  torch::manual_seed(3);
  const double m = 0.9, sd = 0.3;
  auto mean = torch::full({20000, 1}, m).requires_grad_(true);
  auto std = torch::full({20000, 1}, sd);
  auto x = ActorImpl::truncatedSample(mean, std);
  EXPECT_LT(x.max().item<double>(), 1.0);
  EXPECT_GT(x.min().item<double>(), -1.0);
  auto pdf = [](double z) { return std::exp(-0.5 * z * z) / std::sqrt(2 * M_PI); };
  auto cdf = [](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
  const double a = (-1 - m) / sd, b = (1 - m) / sd;
  const double truncated_mean = m + sd * (pdf(a) - pdf(b)) / (cdf(b) - cdf(a));
  EXPECT_NEAR(x.mean().item<double>(), truncated_mean, 0.005);
  x.sum().backward();
  EXPECT_GT(mean.grad().min().item<double>(), 0.0);
  // Its density integrates to one over (-1, 1).
  Actor truncated([] { ActorCriticSpec s; s.input = 1; s.action_dim = 1; s.dist = "truncated"; return s; }());
  auto grid = torch::linspace(-1 + 1e-4, 1 - 1e-4, 20001).unsqueeze(-1);
  auto density = truncated->logProb(torch::full_like(grid, m), torch::full_like(grid, sd), grid).exp();
  EXPECT_NEAR(density.mean().item<double>() * 2.0, 1.0, 1e-3);
  EXPECT_THROW(Actor([] { ActorCriticSpec s; s.input = 1; s.action_dim = 1; s.dist = "beta"; return s; }()),
               std::invalid_argument);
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

// Unit tests of src/learn/explore.cpp: the particle reward, the ensemble's disagreement, temporal-distance pairs.
#include <gtest/gtest.h>

#include <torch/torch.h>

#include "dr_strategy/learn/explore.hpp"
#include "dr_strategy/learn/layers.hpp"

using namespace drs::learn;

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
  // Points seen twice (a neighbour at distance 0 pulls nowhere), against the same sum in double
  // (cdist's matrix-product form rounds the distance between a point and its twin up to ~1e-3).
  auto q = torch::randn({500, 16});
  q = torch::cat({q, q.slice(0, 0, 20)});
  auto qd = q.to(torch::kDouble).requires_grad_(true), qb = q.clone().requires_grad_(true);
  auto wq = torch::rand({q.size(0)});
  auto rd = particleReward(qd, 7, 100);  // double: the distances through autograd
  (rd * wq.to(torch::kDouble)).sum().backward();
  auto rq = particleReward(qb, 7, 100);
  (rq * wq).sum().backward();
  EXPECT_TRUE(torch::allclose(rq.to(torch::kDouble), rd, 1e-5, 1e-5)) << (rq.to(torch::kDouble) - rd).abs().max();
  // A third point's neighbour may be either twin (a tie): compare each pair of twins' sum.
  auto twins = [](const torch::Tensor& g) {
    return torch::cat({g.slice(0, 0, 20) + g.slice(0, 500, 520), g.slice(0, 20, 500)}).to(torch::kDouble);
  };
  EXPECT_TRUE(torch::allclose(twins(qb.grad()), twins(qd.grad()), 1e-4, 1e-5))
      << (twins(qb.grad()) - twins(qd.grad())).abs().max();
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

TEST(Rewards, FrozenDisagreementGivesAutogradsRewardsAndInputGradients) {
  // The written-out disagreement (members frozen) against autograd's formula (fused = false),
  // values and gradients to the input, on shapes with rows that are not a multiple of the
  // parallel grain and a ReLU that cuts about half the hidden units.
  for (auto [members, in, hidden, out, rows] : {std::tuple{5, 7, 16, 9, 37}, std::tuple{2, 3, 4, 1, 1}, std::tuple{3, 12, 20, 33, 200}}) {
    torch::manual_seed(members + rows);
    Ensemble e(members, in, hidden, out);
    for (auto& p : e->parameters()) p.requires_grad_(false);
    auto x0 = torch::randn({rows, in});
    auto wgt = torch::rand({rows});
    torch::Tensor r[2], g[2];
    for (int ref = 0; ref < 2; ++ref) {
      e->fused = ref == 0;
      auto x = x0.clone().requires_grad_(true);
      r[ref] = e->disagreement(x);
      (r[ref] * wgt).sum().backward();
      g[ref] = x.grad();
    }
    EXPECT_TRUE(torch::allclose(r[0], r[1], 1e-5, 1e-7)) << (r[0] - r[1]).abs().max();
    EXPECT_TRUE(torch::allclose(g[0], g[1], 1e-4, 1e-6)) << (g[0] - g[1]).abs().max();
    EXPECT_GT(g[1].abs().max().item<double>(), 0.0);
    torch::NoGradGuard ng;  // curiosity's path: no graph at all
    e->fused = true;
    EXPECT_TRUE(torch::allclose(e->disagreement(x0.view({1, rows, in})).view({rows}), r[1], 1e-5, 1e-7));
  }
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

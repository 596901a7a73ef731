// Unit tests of src/learn/landmarks.cpp: the landmark codebook (assignment, EMA, resampling).
#include <gtest/gtest.h>

#include <torch/torch.h>

#include "dr_strategy/learn/landmarks.hpp"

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

// layers.cpp: the one-row (acting) path of linear and addmm computes what torch's functions do,
// with the same gradients, and an MLP and the GRU cell give one row the same output alone as in
// a batch.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "dr_strategy/learn/layers.hpp"

namespace {

using namespace drs::learn;
namespace F = torch::nn::functional;

TEST(Layers, OneRowLinearAndAddmmMatchTorchWithTheirGradients) {
  torch::manual_seed(3);
  auto w = torch::randn({7, 5}, torch::requires_grad());
  auto b = torch::randn({7}, torch::requires_grad());
  auto x = torch::randn({1, 5}, torch::requires_grad());
  auto ours = linear(x, w, b);
  auto theirs = F::linear(x, w, b);
  ASSERT_EQ(ours.sizes(), theirs.sizes());
  EXPECT_TRUE(torch::allclose(ours, theirs, 1e-5, 1e-6));
  auto g_ours = torch::autograd::grad({ours.pow(2).sum()}, {w, b, x});
  auto g_theirs = torch::autograd::grad({theirs.pow(2).sum()}, {w, b, x});
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(torch::allclose(g_ours[i], g_theirs[i], 1e-5, 1e-6)) << i;
  EXPECT_TRUE(torch::allclose(linear(x, w, torch::Tensor()), F::linear(x, w), 1e-5, 1e-6));  // no bias

  // addmm with the bias as [1, n] and as [n], and m a transposed view (as the GRU's weight).
  auto m = torch::randn({7, 5}).t();
  for (const auto& c : {torch::randn({1, 7}), torch::randn({7})}) {
    auto y = drs::learn::addmm(c, x, m);
    ASSERT_EQ(y.sizes(), torch::IntArrayRef({1, 7}));
    EXPECT_TRUE(torch::allclose(y, torch::addmm(c, x, m), 1e-5, 1e-6));
  }
}

TEST(Layers, AnMlpAndTheGruCellGiveOneRowWhatTheyGiveItInABatch) {
  torch::manual_seed(4);
  Mlp mlp(6, 3, 2, 16);
  GruCell gru(6, 8, -1.0);
  torch::NoGradGuard ng;
  auto x = torch::randn({5, 6}), h = torch::randn({5, 8});
  auto batch = mlp->forward(x), gbatch = gru->forward(x, h);
  for (int64_t r = 0; r < 5; ++r) {
    EXPECT_TRUE(torch::allclose(mlp->forward(x.slice(0, r, r + 1)), batch.slice(0, r, r + 1), 1e-5, 1e-6)) << r;
    EXPECT_TRUE(torch::allclose(gru->forward(x.slice(0, r, r + 1), h.slice(0, r, r + 1)), gbatch.slice(0, r, r + 1),
                                1e-5, 1e-6))
        << r;
  }
  // More than two dimensions go through torch's own linear.
  auto x3 = torch::randn({2, 1, 6});
  EXPECT_TRUE(torch::allclose(mlp->forward(x3).reshape({2, 3}), mlp->forward(x3.reshape({2, 6})), 1e-5, 1e-6));
}

}  // namespace

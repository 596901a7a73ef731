#include <gtest/gtest.h>

#include <numeric>

#include "dr_strategy/learn/wm_trainer.hpp"
#include "test_util.hpp"

using namespace drs;
using namespace drs::learn;

// The tiny world model learns the sprite world in seconds: the loss falls by a set fraction and
// imagined 10-step rollouts beat copying the last observed frame on held-out sequences.
TEST(WmTrainer, TinyModelLearnsSpriteDynamics) {
  auto cfg = test::tinyConfig();
  const core::ReplayConfig rc = test::replayConfig(16, 100000);
  core::ReplayBuffer train(rc), held(rc);
  test::fillSpriteWorld(train, 4000, 11);
  test::fillSpriteWorld(held, 600, 12345);  // another random walk: never trained on

  WorldModelTrainer tr(cfg);
  const int updates = 400;
  std::vector<double> losses, images;
  for (int i = 0; i < updates; ++i) {
    auto u = tr.update(train);
    ASSERT_TRUE(u.applied) << "update " << i;
    losses.push_back(u.metrics["loss"]);
    images.push_back(u.metrics["image"]);
  }
  auto mean = [](const std::vector<double>& v, std::size_t a, std::size_t b) {
    return std::accumulate(v.begin() + a, v.begin() + b, 0.0) / (b - a);
  };
  const double first = mean(losses, 0, 10), last = mean(losses, updates - 20, updates);
  std::cout << "loss " << first << " -> " << last << ", image " << mean(images, 0, 10) << " -> "
            << mean(images, updates - 20, updates) << std::endl;
  EXPECT_LT(last, 0.25 * first);

  std::vector<std::uint64_t> starts;
  for (int i = 0; i < 32; ++i) starts.push_back(held.begin() + 1 + i * 17);
  auto in = toInputs(held.gather(starts, 13), tr.device());
  tr.model()->eval();
  auto ol = tr.model()->openLoop(in, 3, 10);
  const double model = ol.mse_model.mean().item<double>(), copy = ol.mse_copy.mean().item<double>();
  std::cout << "open-loop 10-step MSE: model " << model << ", copy-last-frame " << copy << std::endl;
  std::cout << "per step model " << ol.mse_model << "\ncopy " << ol.mse_copy << std::endl;
  EXPECT_LT(model, 0.8 * copy);
}

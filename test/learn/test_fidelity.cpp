#include <gtest/gtest.h>

#include <cmath>

#include "dr_strategy/core/error.hpp"
#include "dr_strategy/learn/fidelity_torch.hpp"
#include "dr_strategy/learn/wm_trainer.hpp"
#include "test_util.hpp"

using namespace drs;
using namespace drs::learn;

namespace {

// B random walks of L steps: poses [B, L, 3] and a latent that is the pose itself (x, y, cos,
// sin of the heading), so that a 1-nearest-neighbour probe over them is exact.
struct Walks {
  torch::Tensor pose, latent;
};
Walks walks(int B, int L) {
  torch::manual_seed(3);
  auto step = torch::randn({B, L, 2});
  auto xy = step.cumsum(1);
  auto yaw = (torch::rand({B, L, 1}) * 2 - 1) * 3.0;
  Walks w;
  w.pose = torch::cat({xy, yaw}, 2);
  w.latent = torch::cat({xy, yaw.cos(), yaw.sin()}, 2);
  return w;
}

PoseProbe knnProbe(const torch::Tensor& keys, const torch::Tensor& poses, int k) {
  PoseProbe p;
  p.keys = keys;
  p.poses = poses;
  p.k = k;
  return p;
}

FidelityResult rowsFor(std::vector<int> ks) {
  FidelityResult r;
  for (int k : ks) {
    FidelityRow row;
    row.k = k;
    r.rows.push_back(row);
  }
  return r;
}

// Replay for 16 px sprite walks with their poses (test::fillSpriteWorld).
core::ReplayConfig spriteConfig(std::uint64_t capacity) { return test::replayConfig(16, capacity, 1000, 3); }

// A small measurement of a tiny model: 8 windows of 3 + 5 steps, a k-NN probe of 500 states.
FidelitySpec smallSpec() {
  FidelitySpec spec;
  spec.context = 3;
  spec.horizons = {1, 5};
  spec.sequences = 8;
  spec.probe_states = 500;
  spec.probe = "knn";
  return spec;
}

// A fresh tiny model and 1,200 steps of the sprite world (the first 1,000 to probe, the rest held out).
struct TinyModelAndData {
  RunConfig cfg = test::tinyConfig();
  core::ReplayBuffer data{spriteConfig(10000)};
  WorldModelTrainer tr{cfg};
  TinyModelAndData() { test::fillSpriteWorld(data, 1200, 5); }
};

}  // namespace

// A model that copies its input (imagines that nothing moves) has zero probe error at k = 0 and,
// beyond, exactly the copy-last error: the true move, so it reproduces none of it.
TEST(Fidelity, CopyModelHasZeroFloorAndTheCopyLastErrorBeyond) {
  const int B = 16, C = 3, K = 6;
  auto w = walks(B, C + K);
  auto probe = knnProbe(w.latent.reshape({-1, 4}), w.pose.reshape({-1, 3}), 1);
  auto start = w.latent.select(1, C - 1);
  auto copy = start.unsqueeze(1).expand({B, K, 4}).contiguous();
  auto r = rowsFor({1, 3, 6});
  scorePoses(probe, start, copy, w.pose, C, r);
  ASSERT_TRUE(r.has_pose);
  EXPECT_NEAR(r.floor_pos, 0.0, 1e-5);
  EXPECT_NEAR(r.floor_yaw_deg, 0.0, 1e-3);
  for (const auto& row : r.rows) {
    auto pk = w.pose.select(1, C + row.k - 1), p0 = w.pose.select(1, C - 1);
    const double move = (pk.narrow(1, 0, 2) - p0.narrow(1, 0, 2)).norm(2, 1).mean().item<double>();
    EXPECT_GT(move, 0.5);
    EXPECT_NEAR(row.true_move, move, 1e-5);
    EXPECT_NEAR(row.pos_error, move, 1e-5) << "k " << row.k;
    EXPECT_NEAR(row.share, 0.0, 1e-5);
  }
  // A faithful model (its latents are the true future ones) has zero error and share 1.
  auto r2 = rowsFor({1, 3, 6});
  scorePoses(probe, start, w.latent.narrow(1, C, K).contiguous(), w.pose, C, r2);
  for (const auto& row : r2.rows) {
    EXPECT_NEAR(row.pos_error, 0.0, 1e-5);
    EXPECT_NEAR(row.yaw_error_deg, 0.0, 1e-3);
    EXPECT_NEAR(row.share, 1.0, 1e-5);
  }
}

// The MLP probe, fitted on latents that hold the pose, reads it back (the walks' positions span
// about 10 units), and leaves torch's default generator as it found it.
TEST(Fidelity, MlpProbeReadsThePoseAndKeepsTheGenerator) {
  auto w = walks(64, 40);
  auto probe = knnProbe(w.latent.reshape({-1, 4}), w.pose.reshape({-1, 3}), 1);
  torch::manual_seed(42);
  const auto expected = torch::rand({3});
  torch::manual_seed(42);
  probe.fit(800, 0);
  EXPECT_TRUE(torch::equal(torch::rand({3}), expected)) << "fit() drew from the default generator";
  auto est = probe.predict(w.latent.reshape({-1, 4}));
  auto truth = w.pose.reshape({-1, 3});
  const double pos = (est.narrow(1, 0, 2) - truth.narrow(1, 0, 2)).norm(2, 1).mean().item<double>();
  const double spread = (truth.narrow(1, 0, 2) - truth.narrow(1, 0, 2).mean(0)).norm(2, 1).mean().item<double>();
  auto dyaw = est.select(1, 2) - truth.select(1, 2);
  const double yaw = torch::atan2(dyaw.sin(), dyaw.cos()).abs().mean().item<double>();
  EXPECT_LT(pos, 0.1 * spread) << "mean error " << pos << " against a spread of " << spread;
  EXPECT_LT(yaw, 0.2);
}

// Unknown ground truth (NaN) is left out of the means.
TEST(Fidelity, UnknownPosesAreLeftOut) {
  const int B = 8, C = 2, K = 2;
  auto w = walks(B, C + K);
  auto probe = knnProbe(w.latent.reshape({-1, 4}), w.pose.reshape({-1, 3}), 1);
  auto truth = w.pose.clone();
  truth[0][C + 1][0] = NAN;
  auto start = w.latent.select(1, C - 1);
  auto r = rowsFor({2});
  scorePoses(probe, start, start.unsqueeze(1).expand({B, K, 4}).contiguous(), truth, C, r);
  EXPECT_TRUE(std::isfinite(r.rows[0].pos_error));
  EXPECT_TRUE(std::isfinite(r.rows[0].true_move));
}

// Held-out windows never contain an episode start after their first step.
TEST(Fidelity, StartsAvoidEpisodeBoundaries) {
  core::ReplayBuffer rb(test::replayConfig(4, 1000, 100));
  core::Image im(4, 4);
  for (int g = 0; g < 100; ++g) rb.add(im, {0.f, 0.f}, g % 25 == 0, false);
  auto starts = fidelityStarts({&rb, rb.begin(), rb.end()}, 10, 50);
  ASSERT_FALSE(starts.empty());
  for (auto s : starts)
    for (std::uint64_t g = s + 1; g < s + 10; ++g) EXPECT_FALSE(rb.isFirst(g)) << "window at " << s;
  EXPECT_TRUE(fidelityStarts({&rb, 0, 5}, 10, 4).empty());
}

// The whole measurement on a tiny model: finite rows for every horizon, the probe filled; with
// no ground truth in the data, image errors only.
TEST(Fidelity, MeasuresATinyModelWithAndWithoutPoses) {
  TinyModelAndData t;
  auto& [cfg, data, tr] = t;
  FidelitySpec spec = smallSpec();
  auto r = measureFidelity(*tr.model(), {&data, 0, 1000}, {&data, 1000, 1200}, spec);
  ASSERT_TRUE(r.has_pose);
  EXPECT_EQ(r.rows.size(), 2u);
  EXPECT_EQ(r.sequences, 8);
  EXPECT_EQ(r.probe_states, 500);
  EXPECT_EQ(r.strip.size(), static_cast<std::size_t>(2 * spec.strip_sequences * 8));
  for (const auto& row : r.rows) {
    EXPECT_TRUE(std::isfinite(row.mse_model) && std::isfinite(row.pos_error) && std::isfinite(row.share));
    EXPECT_GT(row.mse_copy, 0.0);
  }
  EXPECT_TRUE(r.recon_mse > 0 && r.recon_mse < 1) << r.recon_mse;
  EXPECT_NE(fidelityTable(r).find("probe floor"), std::string::npos);
  EXPECT_NE(fidelityJson(r).find("\"pos_error\""), std::string::npos);
  EXPECT_NE(fidelityJson(r).find("\"recon_mse\""), std::string::npos);
  EXPECT_GT(fidelityPlot(r, "t").width, 0);
  // The goal latent: the last context frame fed alone for goal_warmup steps, placed by the probe.
  EXPECT_TRUE(std::isfinite(r.goal_pos) && r.goal_pos > 0) << r.goal_pos;
  EXPECT_NE(fidelityTable(r).find("as a goal image"), std::string::npos);
  EXPECT_NE(fidelityJson(r).find("\"goal_pos\""), std::string::npos);
  std::map<std::string, double> m;
  addFidelityMetrics(r, spec.horizons, m);
  EXPECT_DOUBLE_EQ(m.at("fidelity/goal"), r.goal_pos);
  FidelitySpec one = spec;
  one.goal_warmup = 1;
  const auto r1 = measureFidelity(*tr.model(), {&data, 0, 1000}, {&data, 1000, 1200}, one);
  EXPECT_DOUBLE_EQ(r1.floor_pos, r.floor_pos);  // the same windows and probe
  EXPECT_NE(r1.goal_pos, r.goal_pos);            // but the goal's latent took fewer steps

  core::ReplayConfig rc = spriteConfig(10000);
  rc.state_dim = 0;
  core::ReplayBuffer blind(rc);
  test::fillSpriteWorld(blind, 300, 6);
  auto r2 = measureFidelity(*tr.model(), {&blind, 0, 200}, {&blind, 200, 300}, spec);
  EXPECT_FALSE(r2.has_pose);
  EXPECT_EQ(r2.rows.size(), 2u);
  EXPECT_EQ(fidelityJson(r2).find("\"pos_error\""), std::string::npos);
}

// The encoder's view: the floor reads the last observed frame's embedding, so it does not depend
// on the latent at all; the imagined rows read the frames the model draws.
TEST(Fidelity, TheEncodersViewReadsFramesNotTheLatent) {
  TinyModelAndData t;
  auto& [cfg, data, tr] = t;
  FidelitySpec spec = smallSpec();
  spec.probe_input = "embed";
  auto before = measureFidelity(*tr.model(), {&data, 0, 1000}, {&data, 1000, 1200}, spec);
  ASSERT_TRUE(before.has_pose);
  for (const auto& row : before.rows) EXPECT_TRUE(std::isfinite(row.pos_error));
  {
    torch::NoGradGuard ng;
    for (auto& p : tr.model()->rssm->parameters()) p.uniform_(-1, 1);
  }
  auto after = measureFidelity(*tr.model(), {&data, 0, 1000}, {&data, 1000, 1200}, spec);
  EXPECT_DOUBLE_EQ(after.floor_pos, before.floor_pos);
  EXPECT_NE(after.rows[1].pos_error, before.rows[1].pos_error);  // other latents draw other frames
  // The frames themselves as the probe's input (the yardstick of a perfect encoder).
  spec.probe_input = "pixels";
  auto pixels = measureFidelity(*tr.model(), {&data, 0, 1000}, {&data, 1000, 1200}, spec);
  EXPECT_TRUE(std::isfinite(pixels.floor_pos));
  spec.probe_input = "voxels";
  EXPECT_THROW(measureFidelity(*tr.model(), {&data, 0, 1000}, {&data, 1000, 1200}, spec), core::InvalidInput);
}

// After a short training the tiny model's imagined positions beat "nothing moves" (the copy-last
// error) on held-out sprite walks, 5 steps ahead, by a margin.
TEST(Fidelity, TrainingMakesImaginedPositionsBeatCopyingTheLastOne) {
  auto cfg = test::tinyConfig();
  core::ReplayConfig rc = spriteConfig(100000);
  core::ReplayBuffer train(rc), held(rc);
  test::fillSpriteWorld(train, 4000, 11);
  test::fillSpriteWorld(held, 800, 12345);
  WorldModelTrainer tr(cfg);
  FidelitySpec spec;
  spec.context = 3;
  spec.horizons = {5};
  spec.sequences = 48;
  spec.probe_states = 3000;
  spec.probe = "knn";  // the numbers below were measured with it
  spec.probe_k = 3;
  auto before = measureFidelity(*tr.model(), {&train, 0, train.end()}, {&held, 0, held.end()}, spec);
  for (int i = 0; i < 400; ++i) ASSERT_TRUE(tr.update(train).applied);
  auto after = measureFidelity(*tr.model(), {&train, 0, train.end()}, {&held, 0, held.end()}, spec);
  std::cout << "before\n" << fidelityTable(before) << "after\n" << fidelityTable(after);
  // Measured (400 updates, seed 0): floor 1.42 px, k = 5 error 2.59 px against a true move of
  // 3.45 (share 25%); untrained: share -111%.
  EXPECT_LT(after.floor_pos, 2.0) << "the probe reads the sprite's position to within two pixels";
  EXPECT_LT(after.rows[0].pos_error, 0.85 * after.rows[0].true_move);
  EXPECT_GT(after.rows[0].share, before.rows[0].share + 0.5);
  // And it draws what it has just seen: the reconstruction of the last observed frame.
  EXPECT_LT(after.recon_mse, 0.5 * before.recon_mse);
}

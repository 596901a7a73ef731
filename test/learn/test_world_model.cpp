#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "dr_strategy/core/error.hpp"
#include "dr_strategy/learn/wm_trainer.hpp"
#include "test_util.hpp"

using namespace drs;
using namespace drs::learn;

namespace {
core::ReplayBuffer spriteReplay(int steps, std::uint64_t seed, int size = 16) {
  core::ReplayBuffer rb(test::replayConfig(size, 100000));
  test::fillSpriteWorld(rb, steps, seed);
  return rb;
}
}  // namespace

TEST(WorldModel, ShapesAndDtypes) {
  auto cfg = test::tinyConfig();
  torch::manual_seed(0);
  WorldModel wm(cfg.world_model);
  auto rb = spriteReplay(300, 1);
  std::mt19937_64 rng(0);
  auto in = toInputs(rb.sample(4, 7, rng), torch::kCPU);
  EXPECT_EQ(in.image.scalar_type(), torch::kUInt8);
  EXPECT_EQ(in.image.sizes(), (std::vector<int64_t>{4, 7, 16, 16, 3}));
  EXPECT_EQ(in.action.sizes(), (std::vector<int64_t>{4, 7, 2}));
  auto l = wm->loss(in);
  const int E = cfg.world_model.embedDim(), F = cfg.world_model.featDim();
  EXPECT_EQ(l.embed.sizes(), (std::vector<int64_t>{4, 7, E}));
  EXPECT_EQ(l.feat.sizes(), (std::vector<int64_t>{4, 7, F}));
  for (auto* t : {&l.total, &l.kl_loss, &l.kl_value, &l.image_loss, &l.embed_loss}) {
    EXPECT_EQ(t->dim(), 0);
    EXPECT_TRUE(std::isfinite(t->item<double>()));
  }
  EXPECT_EQ(wm->decode(l.feat).sizes(), (std::vector<int64_t>{4, 7, 3, 16, 16}));
  EXPECT_EQ(wm->embed_head->forward(l.feat).sizes(), (std::vector<int64_t>{4, 7, E}));
}

TEST(WorldModel, TwoFrameEncoderSeesEachFrameBesideTheOneBefore) {
  auto cfg = test::tinyConfig();
  cfg.world_model.encoder.frames = 2;
  torch::manual_seed(0);
  WorldModel wm(cfg.world_model);
  auto rb = spriteReplay(300, 2);
  std::mt19937_64 rng(0);
  auto in = toInputs(rb.sample(3, 6, rng), torch::kCPU);
  in.is_first.zero_();
  in.is_first[1][3] = 1;
  const int64_t B = 3, T = 6, S = 16;
  auto x = wm->preprocess(in.image);
  auto pairs = wm->encoderInput(x, B, T, in.is_first).view({B, T, 6, S, S});
  auto v = x.view({B, T, 3, S, S});
  EXPECT_TRUE(torch::equal(pairs.narrow(2, 3, 3), v));                                      // the frame itself
  EXPECT_TRUE(torch::equal(pairs.narrow(2, 0, 3).narrow(1, 1, 2), v.narrow(1, 0, 2)));      // beside the one before
  EXPECT_TRUE(torch::equal(pairs[0][0].narrow(0, 0, 3), v[0][0]));                         // a sequence's first: itself
  EXPECT_TRUE(torch::equal(pairs[1][3].narrow(0, 0, 3), v[1][3]));                         // is_first: itself
  EXPECT_TRUE(torch::equal(pairs[1][4].narrow(0, 0, 3), v[1][3]));
  auto l = wm->loss(in);
  EXPECT_EQ(l.embed.sizes(), (std::vector<int64_t>{B, T, cfg.world_model.embedDim()}));
  EXPECT_TRUE(std::isfinite(l.total.item<double>()));
  // One frame per input is the paper's encoder; the architecture check tells them apart.
  auto one = test::tinyConfig();
  auto diff = architectureDiff(one.world_model, cfg.world_model);
  ASSERT_EQ(diff.size(), 1u);
  EXPECT_NE(diff[0].find("encoder.frames"), std::string::npos) << diff[0];
}

TEST(WorldModel, PreprocessIsChannelFirstScaled) {
  auto cfg = test::tinyConfig();
  WorldModel wm(cfg.world_model);
  auto img = torch::zeros({1, 1, 16, 16, 3}, torch::kUInt8);
  img[0][0][2][5][1] = 255;  // row 2, column 5, green
  auto x = wm->preprocess(img);
  EXPECT_EQ(x.sizes(), (std::vector<int64_t>{1, 3, 16, 16}));
  EXPECT_FLOAT_EQ(x[0][1][2][5].item<float>(), 0.5f);
  EXPECT_FLOAT_EQ(x[0][0][2][5].item<float>(), -0.5f);
  EXPECT_FLOAT_EQ(x[0][1][5][2].item<float>(), -0.5f);
}

TEST(WorldModel, PaperSizesGiveTheReferenceShapes) {
  auto cfg = learn::loadRunConfig(test::presetPath("paper"));
  cfg.world_model.action_dim = 2;
  cfg.world_model.encoder.depth = 4;  // keep the test fast; the layout is the same
  cfg.world_model.decoder.depth = 4;
  ConvEncoder enc(cfg.world_model);
  EXPECT_EQ(enc->forward(torch::zeros({2, 3, 64, 64})).sizes(), (std::vector<int64_t>{2, 4 * 8 * 4}));
  for (const char* kind : {"conv_transpose", "subpixel"}) {
    cfg.world_model.decoder.kind = kind;
    ConvDecoder dec(cfg.world_model);
    EXPECT_EQ(dec->forward(torch::zeros({2, 1224})).sizes(), (std::vector<int64_t>{2, 3, 64, 64})) << kind;
  }
}

TEST(WorldModel, SubpixelLayerEqualsKernel6TransposedConv) {
  // The sub-pixel layer's function class is exactly that of a stride-2 kernel-6 transposed conv:
  // map random transposed-conv weights into it and compare outputs.
  torch::manual_seed(5);
  const int ci = 3, co = 2, H = 5;
  auto convt = torch::nn::ConvTranspose2d(torch::nn::ConvTranspose2dOptions(ci, co, 6).stride(2).bias(false));
  auto conv = torch::nn::Conv2d(torch::nn::Conv2dOptions(ci, 4 * co, 3).padding(2).bias(false));
  {
    torch::NoGradGuard ng;
    auto W = convt->weight;  // [ci, co, 6, 6]
    for (int c = 0; c < co; ++c)
      for (int p = 0; p < 2; ++p)
        for (int q = 0; q < 2; ++q)
          for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b)
              conv->weight.select(0, c * 4 + p * 2 + q).select(1, a).select(1, b).copy_(
                  W.select(1, c).select(1, 2 * (2 - a) + p).select(1, 2 * (2 - b) + q));
  }
  auto x = torch::randn({2, ci, H, H});
  auto y1 = convt->forward(x);
  auto y2 = torch::pixel_shuffle(conv->forward(x), 2);
  ASSERT_EQ(y1.sizes(), y2.sizes());
  EXPECT_TRUE(torch::allclose(y1, y2, 1e-5, 1e-5));
  // The channels-last shuffle used by the decoder is the same permutation.
  auto z = conv->forward(x).contiguous(torch::MemoryFormat::ChannelsLast);
  EXPECT_TRUE(torch::equal(subpixelShuffle(z), torch::pixel_shuffle(z, 2)));
}

TEST(WorldModel, TransposedConvByPhasesIsTorchsTransposedConvWithItsGradients) {
  // The paper's decoder layers (kernels 5 and 6, and 3, 4; its first layer grows a 1 x 1 map),
  // channels-last as the decoder runs them.
  torch::manual_seed(0);
  for (int64_t side : {1, 6})
  for (int64_t k : {3, 4, 5, 6}) {
    auto x = torch::randn({3, 5, side, side}).contiguous(torch::MemoryFormat::ChannelsLast).requires_grad_(true);
    auto w = torch::randn({5, 4, k, k}).contiguous(torch::MemoryFormat::ChannelsLast).requires_grad_(true);
    auto b = torch::randn({4}).requires_grad_(true);
    auto ref = torch::conv_transpose2d(x, w, b, /*stride=*/2);
    auto got = transposedConvStride2(x, w, b);
    ASSERT_EQ(got.sizes(), ref.sizes()) << "k = " << k << ", side " << side;
    EXPECT_TRUE(torch::allclose(got, ref, 1e-4, 1e-5)) << "k = " << k << ", side " << side;
    auto g = torch::randn_like(ref);
    auto grads_ref = torch::autograd::grad({ref}, {x, w, b}, {g});
    auto grads_got = torch::autograd::grad({got}, {x, w, b}, {g});
    for (size_t i = 0; i < 3; ++i)
      EXPECT_TRUE(torch::allclose(grads_got[i], grads_ref[i], 1e-4, 1e-4)) << "k = " << k << ", input " << i;
  }
}

TEST(WorldModel, LinearStartDecoderComputesTheProjectionAndFirstLayerAsOneMap) {
  // The paper's decoder: a dense projection, then a transposed conv of the 1x1 map, with no
  // activation between them: one linear map. Fold random weights of the two into the linear
  // start and compare whole decoders.
  auto cfg = learn::loadRunConfig(test::presetPath("paper"));
  cfg.world_model.action_dim = 2;
  cfg.world_model.decoder.depth = 2;
  torch::manual_seed(3);
  ConvDecoder paper(cfg.world_model);
  auto ls_cfg = cfg;
  ls_cfg.world_model.decoder.linear_start = true;
  ConvDecoder ls(ls_cfg.world_model);
  auto P = paper->named_parameters(), L = ls->named_parameters();
  ASSERT_EQ(L.size() + 2, P.size());  // the first transposed conv's weight and bias are folded in
  {
    torch::NoGradGuard ng;
    auto A = P["linear_in.weight"], a0 = P["linear_in.bias"];  // [J, F], [J]
    auto W0 = P["layers.0.weight"], b0 = P["layers.0.bias"];   // [J, C, k, k], [C]
    const int64_t J = W0.size(0), C = W0.size(1), k = W0.size(2);
    auto Wf = W0.reshape({J, C * k * k});  // row j: its contribution to (c, a, b) channel-major
    L["linear_in.weight"].copy_(torch::matmul(Wf.t(), A));
    L["linear_in.bias"].copy_(torch::matmul(Wf.t(), a0) + b0.repeat_interleave(k * k));
    for (int i = 1; i < 4; ++i)
      for (const char* w : {"weight", "bias"})
        L["layers." + std::to_string(i - 1) + "." + w].copy_(P["layers." + std::to_string(i) + "." + w]);
  }
  auto feat = torch::randn({3, cfg.world_model.featDim()});
  auto y1 = paper->forward(feat), y2 = ls->forward(feat);
  ASSERT_EQ(y1.sizes(), y2.sizes());
  EXPECT_TRUE(torch::allclose(y1, y2, 1e-4, 1e-4)) << (y1 - y2).abs().max().item<double>();
  // Explicit channels, on the cpu preset's sub-pixel layers.
  auto cpu = learn::loadRunConfig(test::presetPath("cpu"));
  cpu.world_model.action_dim = 2;
  cpu.world_model.decoder.linear_start = true;
  cpu.world_model.decoder.channels = {24, 8};
  ConvDecoder wide(cpu.world_model);
  EXPECT_EQ(wide->forward(torch::zeros({2, cpu.world_model.featDim()})).sizes(), (std::vector<int64_t>{2, 3, 32, 32}));
  EXPECT_EQ(wide->named_parameters()["linear_in.weight"].size(0), 24 * 5 * 5);
  EXPECT_EQ(wide->named_parameters()["layers.0.weight"].size(0), 4 * 8);
}

TEST(WorldModel, EveryParameterGetsAGradient) {
  // Free nats 0: under free nats a fresh model's KL (the only path to the prior net) is flat.
  auto cfg = test::tinyConfig({"world_model.embed_head.grad=true", "world_model.kl.free=0.0"});
  cfg.world_model.action_dim = 2;
  torch::manual_seed(0);
  WorldModel wm(cfg.world_model);
  auto rb = spriteReplay(300, 2);
  std::mt19937_64 rng(0);
  auto l = wm->loss(toInputs(rb.sample(4, 8, rng), torch::kCPU));
  l.total.backward();
  for (const auto& p : wm->named_parameters()) {
    ASSERT_TRUE(p.value().grad().defined()) << p.key();
    EXPECT_GT(p.value().grad().abs().sum().item<double>(), 0.0) << p.key();
  }
}

TEST(WorldModel, GaussianLatentsGiveEveryParameterAGradient) {
  // rssm.discrete false: the same model over Gaussian latents, with the prior's image and embedding
  // losses (which read the prior's expected latent) and overshooting (the Gaussian KL over
  // several prior steps) on, so every path is exercised.
  auto cfg = test::tinyConfig({"world_model.rssm.discrete=false", "world_model.kl.free=0.0",
                               "world_model.loss_scales.prior_image=1.0", "world_model.loss_scales.prior_embed=1.0",
                               "world_model.kl.overshoot=3"});
  cfg.world_model.action_dim = 2;
  torch::manual_seed(0);
  WorldModel wm(cfg.world_model);
  EXPECT_EQ(cfg.world_model.featDim(), cfg.world_model.rssm.stoch + cfg.world_model.rssm.deter);
  auto rb = spriteReplay(300, 2);
  std::mt19937_64 rng(0);
  auto l = wm->loss(toInputs(rb.sample(4, 8, rng), torch::kCPU));
  EXPECT_TRUE(std::isfinite(l.total.item<double>()));
  EXPECT_GT(l.kl_value.mean().item<double>(), 0.0);
  ASSERT_TRUE(l.overshoot_loss.defined());
  EXPECT_GT(l.overshoot_loss.item<double>(), 0.0);
  l.total.backward();
  for (const auto& p : wm->named_parameters()) {
    ASSERT_TRUE(p.value().grad().defined()) << p.key();
    EXPECT_GT(p.value().grad().abs().sum().item<double>(), 0.0) << p.key();
  }
}

TEST(WorldModel, EmbedHeadDoesNotShapeTheStateByDefault) {
  auto cfg = test::tinyConfig();
  torch::manual_seed(0);
  WorldModel wm(cfg.world_model);
  auto rb = spriteReplay(300, 2);
  std::mt19937_64 rng(0);
  auto l = wm->loss(toInputs(rb.sample(4, 8, rng), torch::kCPU));
  l.embed_loss.backward();
  EXPECT_GT(wm->embed_head->parameters()[0].grad().abs().sum().item<double>(), 0.0);
  for (const auto& p : wm->encoder->parameters()) EXPECT_FALSE(p.grad().defined() && p.grad().abs().sum().item<double>() > 0);
}

namespace {

// The tiny model with one loss switch set (`on`) beside the same weights without it (`off`), and
// their losses on one batch with the same samples (same seeds).
struct SwitchedLoss {
  WorldModel off{nullptr}, on{nullptr};
  WmLoss base, l;
};
SwitchedLoss switchedLoss(const std::string& setting) {
  auto rb = spriteReplay(300, 2);
  std::mt19937_64 rng(0);
  auto in = toInputs(rb.sample(4, 8, rng), torch::kCPU);
  auto plain = test::tinyConfig(), cfg = test::tinyConfig({setting});
  plain.world_model.action_dim = cfg.world_model.action_dim = 2;
  SwitchedLoss s;
  torch::manual_seed(0);
  s.off = WorldModel(plain.world_model);
  torch::manual_seed(0);
  s.on = WorldModel(cfg.world_model);
  torch::manual_seed(1);
  s.l = s.on->loss(in);
  torch::manual_seed(1);
  s.base = s.off->loss(in);
  return s;
}

// Sum of |gradient| over the recurrent cell's parameters.
double cellGrad(WorldModel& wm) {
  double g = 0;
  for (const auto& p : wm->rssm->named_parameters())
    if (p.key().find("cell") != std::string::npos && p.value().grad().defined()) g += p.value().grad().abs().sum().item<double>();
  return g;
}

// Sum of |gradient| over a module's parameters (a parameter without a gradient counts 0).
double gradSum(const torch::nn::Module& m) {
  double g = 0;
  for (const auto& p : m.parameters())
    if (p.grad().defined()) g += p.grad().abs().sum().item<double>();
  return g;
}

// The switched loss `part` is absent without its switch, positive with it, and adds to the
// total at `scale`.
void expectAddedLoss(const SwitchedLoss& s, torch::Tensor WmLoss::*part, double scale) {
  EXPECT_FALSE((s.base.*part).defined());  // the paper's loss: off by default
  ASSERT_TRUE((s.l.*part).defined());
  EXPECT_GT((s.l.*part).item<double>(), 0.0);
  EXPECT_NEAR(s.l.total.item<double>(), s.base.total.item<double>() + scale * (s.l.*part).item<double>(), 1e-3);
}

}  // namespace

TEST(WorldModel, PriorEmbedLossTrainsTheDynamicsToPredictTheNextEmbedding) {
  auto s = switchedLoss("world_model.loss_scales.prior_embed=0.5");
  expectAddedLoss(s, &WmLoss::prior_embed_loss, 0.5);
  // Its gradient reaches the recurrent dynamics and the embedding head, never the decoder.
  s.l.prior_embed_loss.backward();
  EXPECT_GT(cellGrad(s.on), 0.0);
  EXPECT_GT(gradSum(*s.on->embed_head), 0.0);
  EXPECT_EQ(gradSum(*s.on->decoder), 0.0);
}

TEST(WorldModel, PriorImageLossTrainsTheDynamicsToPredictTheNextFrame) {
  auto s = switchedLoss("world_model.loss_scales.prior_image=0.5");
  expectAddedLoss(s, &WmLoss::prior_image_loss, 0.5);
  // Its gradient reaches the recurrent dynamics (the state before the frame), not only the decoder.
  s.l.prior_image_loss.backward();
  EXPECT_GT(cellGrad(s.on), 0.0);
}

TEST(WorldModel, OvershootingTrainsTheMultiStepPriorAndMasksRolloutsAcrossEpisodes) {
  auto s = switchedLoss("world_model.kl.overshoot=4");
  expectAddedLoss(s, &WmLoss::overshoot_loss, 1.0);  // kl.overshoot_scale's default
  // Its gradient reaches the dynamics and the encoder (through the start state), never the decoder.
  s.l.overshoot_loss.backward();
  EXPECT_GT(cellGrad(s.on), 0.0);
  EXPECT_GT(gradSum(*s.on->encoder), 0.0);
  EXPECT_EQ(gradSum(*s.on->decoder), 0.0);

  // A rollout never crosses an is_first: with an episode start every other step no two-step
  // rollout is left, and the loss is zero; with one every third step only d = 2 remains.
  auto rb = spriteReplay(300, 2);
  std::mt19937_64 rng(0);
  auto in = toInputs(rb.sample(4, 8, rng), torch::kCPU);
  torch::NoGradGuard ng;
  auto every = [&](int k) {
    WmInputs x = in;
    x.is_first = torch::zeros_like(in.is_first);
    for (int64_t t = 0; t < x.is_first.size(1); t += k) x.is_first.select(1, t).fill_(1.0);
    return s.on->overshootLoss(x, s.on->rssm->observe(s.on->encode(x.image), x.action, x.is_first));
  };
  EXPECT_EQ(every(2).item<double>(), 0.0);
  EXPECT_GT(every(3).item<double>(), 0.0);
  auto cfg = test::tinyConfig();
  EXPECT_THROW(test::tinyConfig({"world_model.kl.overshoot=" + std::to_string(cfg.world_model.length)}), core::ConfigError);
}

TEST(WorldModel, InverseDynamicsLossReadsTheActionBetweenTwoStatesAndShapesThem) {
  auto rb = spriteReplay(300, 2);
  std::mt19937_64 rng(0);
  auto in = toInputs(rb.sample(4, 8, rng), torch::kCPU);
  auto cfg = test::tinyConfig({"world_model.loss_scales.inverse=2.0"});
  cfg.world_model.action_dim = 2;
  torch::manual_seed(0);
  WorldModel wm(cfg.world_model);
  ASSERT_TRUE(wm->inverse_head);
  torch::manual_seed(1);
  auto l = wm->loss(in);
  ASSERT_TRUE(l.inverse_loss.defined());
  // Its value is the head's squared error on the steps that have a step before them.
  {
    torch::NoGradGuard ng;
    const int64_t T = in.action.size(1);
    // It reads state t-1 and only the stochastic part of state t: the deterministic state at t
    // is computed from action t and would hand the head its answer.
    auto x = WorldModelImpl::inverseInput(l.feat, l.obs.post.stoch);
    const int64_t S = cfg.world_model.rssm.stoch * cfg.world_model.rssm.classes;
    ASSERT_EQ(x.size(-1), cfg.world_model.featDim() + S);
    EXPECT_TRUE(torch::equal(x.narrow(-1, 0, cfg.world_model.featDim()), l.feat.narrow(1, 0, T - 1)));
    EXPECT_TRUE(torch::equal(x.narrow(-1, cfg.world_model.featDim(), S), l.obs.post.stoch.narrow(1, 1, T - 1).flatten(-2)));
    auto pred = wm->inverse_head->forward(x);
    auto keep = 1 - in.is_first.narrow(1, 1, T - 1);
    auto want = ((pred - in.action.narrow(1, 1, T - 1)).square().sum(-1) * keep).sum() / keep.sum();
    EXPECT_NEAR(l.inverse_loss.item<double>(), want.item<double>(), 1e-5);
  }
  // It shapes the states themselves: the encoder and the recurrent cell get its gradient.
  l.inverse_loss.backward();
  double enc = 0, cell = 0;
  for (const auto& p : wm->encoder->parameters()) enc += p.grad().defined() ? p.grad().abs().sum().item<double>() : 0;
  for (const auto& p : wm->rssm->named_parameters())
    if (p.key().find("cell") != std::string::npos && p.value().grad().defined()) cell += p.value().grad().abs().sum().item<double>();
  EXPECT_GT(enc, 0.0);
  EXPECT_GT(cell, 0.0);
  // Off by default (the paper's model has no such head).
  auto plain = test::tinyConfig();
  plain.world_model.action_dim = 2;
  WorldModel off(plain.world_model);
  EXPECT_FALSE(off->inverse_head);
  EXPECT_FALSE(off->loss(in).inverse_loss.defined());
}

TEST(WorldModel, CompassGoesIntoThePosteriorAndIsDecodedFromTheState) {
  // toInputs: cos, sin of the recorded yaw; an unknown (NaN) yaw is zeros and not known.
  core::ReplayBuffer rb(test::replayConfig(16, 100, 100, 3));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int t = 0; t < 8; ++t)
    rb.add(core::Image(16, 16), {0.f, 0.f}, t == 0, false, {0.f, 0.f, t == 3 ? nan : 0.5f * t});
  auto x = toInputs(rb.gather({0}, 8), torch::kCPU);
  ASSERT_TRUE(x.compass.defined());
  EXPECT_NEAR(x.compass[0][2][0].item<double>(), std::cos(1.0), 1e-6);
  EXPECT_NEAR(x.compass[0][2][1].item<double>(), std::sin(1.0), 1e-6);
  EXPECT_EQ(x.compass[0][3].abs().sum().item<double>(), 0.0);
  EXPECT_EQ(x.compass_known.sum().item<double>(), 7.0);

  auto sprites = spriteReplay(300, 2);
  std::mt19937_64 rng(0);
  auto in = toInputs(sprites.sample(4, 8, rng), torch::kCPU);
  auto randomYaws = [&](WmInputs& b) {  // a heading the frames do not show, turning at random
    auto yaw = (torch::rand({4, 1}) * 6.28 + torch::randn({4, 8}).mul(0.3).cumsum(1));
    b.compass = torch::stack({yaw.cos(), yaw.sin()}, -1);
    b.compass_known = torch::ones({4, 8});
  };
  randomYaws(in);
  auto cfg = test::tinyConfig({"world_model.compass=true"});  // loss_scales.compass: 10
  torch::manual_seed(0);
  WorldModel wm(cfg.world_model);
  auto l = wm->loss(in);
  ASSERT_TRUE(l.compass_loss.defined());
  EXPECT_GT(l.compass_loss.item<double>(), 0.0);
  const auto& c = cfg.world_model;
  EXPECT_NEAR(l.total.item<double>(), c.kl.scale * l.kl_loss.item<double>() + c.image_scale * l.image_loss.item<double>() +
                                          c.embed_scale * l.embed_loss.item<double>() + 10 * l.compass_loss.item<double>(),
              1e-3);
  // The posterior reads it: another heading, another first posterior.
  {
    torch::NoGradGuard ng;
    auto e = wm->encode(in.image);
    auto a = wm->rssm->observe(wm->postInput(e, in.compass), in.action, in.is_first, nullptr, false).post;
    auto b = wm->rssm->observe(wm->postInput(e, -in.compass), in.action, in.is_first, nullptr, false).post;
    EXPECT_GT((a.logits.select(1, 0) - b.logits.select(1, 0)).abs().sum().item<double>(), 1e-3);
    EXPECT_EQ(wm->postInput(e, torch::Tensor()).size(-1), e.size(-1) + 2);  // unknown: zeros
  }
  // Unknown headings are not scored; a model without the compass ignores it (the paper's).
  WmInputs unknown = in;
  unknown.compass_known = torch::zeros({4, 8});
  EXPECT_EQ(wm->loss(unknown).compass_loss.item<double>(), 0.0);
  WorldModel plain(test::tinyConfig().world_model);
  EXPECT_FALSE(plain->loss(in).compass_loss.defined());
  EXPECT_TRUE(plain->postInput(in.image, in.compass).is_same(in.image));

  // Learning: the state carries the heading it was given, the head reads it back (at scale 1
  // the image loss's gradient drowns it for hundreds of updates: 0.53 -> 0.42 in 600).
  WorldModelTrainer tr(cfg);
  double first = 0, last = 0;
  for (int i = 0; i < 200; ++i) {
    auto b = toInputs(sprites.sample(4, 8, rng), torch::kCPU);
    randomYaws(b);
    const double v = tr.update(b).metrics.at("compass");
    if (i < 10) first += v / 10;
    if (i >= 190) last += v / 10;
  }
  EXPECT_LT(last, 0.5 * first) << "compass loss " << first << " -> " << last;
}

TEST(WorldModel, CompassDropoutFeedsWholeSequencesWithoutTheirHeadingInTrainingOnly) {
  auto sprites = spriteReplay(300, 2);
  std::mt19937_64 rng(0);
  auto in = toInputs(sprites.sample(8, 6, rng), torch::kCPU);
  auto yaw = torch::rand({8, 6}) * 6.28;
  in.compass = torch::stack({yaw.cos(), yaw.sin()}, -1);
  in.compass_known = torch::ones({8, 6});
  // The first step's posterior logits depend only on the input: compare them with and without
  // the heading, per sequence.
  auto withoutHeading = [&](WorldModel& wm, double p) {
    torch::NoGradGuard ng;
    const auto l = wm->loss(in);
    auto none = wm->rssm->observe(wm->postInput(l.embed, torch::Tensor()), in.action, in.is_first, nullptr, false).post;
    auto d = (l.obs.post.logits.select(1, 0) - none.logits.select(1, 0)).abs().flatten(1).sum(-1);
    EXPECT_GT(l.compass_loss.item<double>(), 0.0) << "p " << p;  // still scored
    return d.lt(1e-6).sum().item<int64_t>();
  };
  for (double p : {0.0, 0.5, 1.0}) {
    auto cfg = test::tinyConfig({"world_model.compass=true", "world_model.compass_dropout=" + std::to_string(p)});
    torch::manual_seed(1);
    WorldModel wm(cfg.world_model);
    wm->train();
    int64_t dropped = 0;
    for (int i = 0; i < 10; ++i) dropped += withoutHeading(wm, p);
    if (p == 0.0) EXPECT_EQ(dropped, 0);
    if (p == 1.0) EXPECT_EQ(dropped, 80);
    if (p == 0.5) {
      EXPECT_GT(dropped, 20);
      EXPECT_LT(dropped, 60);
    }
    wm->eval();  // outside training every heading goes in
    EXPECT_EQ(withoutHeading(wm, p), 0) << "p " << p;
  }
  EXPECT_THROW(test::tinyConfig({"world_model.compass_dropout=1.5"}), core::ConfigError);
}

TEST(WorldModel, NonFiniteUpdateIsSkippedAndCounted) {
  auto cfg = test::tinyConfig();
  WorldModelTrainer tr(cfg);
  auto rb = spriteReplay(300, 3);
  std::mt19937_64 rng(0);
  auto in = toInputs(rb.sample(4, 8, rng), torch::kCPU);
  auto before = tr.model()->parameters()[0].clone();
  auto bad = in;
  bad.action = in.action.clone();
  bad.action[0][3][0] = std::numeric_limits<float>::quiet_NaN();
  auto u = tr.update(bad);
  EXPECT_FALSE(u.applied);
  EXPECT_EQ(tr.skipped(), 1);
  EXPECT_EQ(tr.updates(), 0);
  EXPECT_TRUE(torch::equal(before, tr.model()->parameters()[0]));
  u = tr.update(in);
  EXPECT_TRUE(u.applied);
  EXPECT_EQ(tr.updates(), 1);
  EXPECT_FALSE(torch::equal(before, tr.model()->parameters()[0]));
}

TEST(WorldModel, RefusesMissingActionDim) {
  auto cfg = test::tinyConfig();
  cfg.world_model.action_dim = 0;
  EXPECT_THROW(WorldModel{cfg.world_model}, core::ConfigError);
  EXPECT_THROW(parseDevice("gpu7"), core::ConfigError);
}

// A goal image has no heading. headings = 0 feeds zeros; H > 0 tries H headings and keeps, per
// goal, the posterior that the embedding head reads back nearest the goal's embedding.
TEST(WorldModel, GoalLatentsTryHeadingsAndKeepTheOneThatExplainsTheImage) {
  auto cfg = test::tinyConfig({"world_model.compass=true"});
  torch::manual_seed(3);
  WorldModel wm(cfg.world_model);
  wm->eval();
  torch::NoGradGuard ng;
  auto sprites = spriteReplay(300, 4);
  std::mt19937_64 rng(0);
  auto in = toInputs(sprites.sample(5, 1, rng), torch::kCPU);
  auto embed = wm->encode(in.image, in.is_first).view({5, -1});
  const int B = 5, H = 8, warm = 3;
  // Each candidate by hand: the goal fed `warm` zero-action steps with one fixed heading.
  auto withHeading = [&](const torch::Tensor& compass) {
    RssmState s = wm->rssm->initial(B);
    auto zero = torch::zeros({B, 2});
    for (int k = 0; k < warm; ++k)
      s = wm->rssm->obsStep(s, zero, wm->postInput(embed, compass), torch::full({B}, k == 0 ? 1.0f : 0.0f), false).post;
    return s;
  };
  const RssmState none = wm->goalLatent(embed, warm), zeros = withHeading(torch::zeros({B, 2}));
  EXPECT_TRUE(torch::allclose(none.deter, zeros.deter, 1e-5, 1e-6));
  const RssmState picked = wm->goalLatent(embed, warm, H);
  ASSERT_EQ(picked.deter.sizes(), none.deter.sizes());
  ASSERT_EQ(picked.stoch.sizes(), none.stoch.sizes());
  std::vector<torch::Tensor> deters, errs;
  for (int h = 0; h < H; ++h) {
    const double yaw = 2 * M_PI * h / H;
    auto c = torch::tensor({static_cast<float>(std::cos(yaw)), static_cast<float>(std::sin(yaw))}).expand({B, 2});
    const RssmState s = withHeading(c);
    deters.push_back(s.deter);
    errs.push_back((wm->embed_head->forward(wm->rssm->feat(s)) - embed).square().sum(-1));
  }
  auto best = torch::stack(errs).argmin(0);  // [B]
  int distinct = 0;
  for (int b = 0; b < B; ++b) {
    const int h = static_cast<int>(best[b].item<int64_t>());
    EXPECT_TRUE(torch::allclose(picked.deter[b], deters[h][b], 1e-5, 1e-6)) << "goal " << b << " heading " << h;
    distinct += !torch::allclose(picked.deter[b], none.deter[b], 1e-4, 1e-5);
  }
  EXPECT_GT(distinct, 0);  // the heading goes into the posterior: other latents than the zeros'
  // One heading tried is that heading (yaw 0), not the zeros.
  EXPECT_TRUE(torch::allclose(wm->goalLatent(embed, warm, 1).deter, deters[0], 1e-5, 1e-6));
  auto plain = test::tinyConfig();
  WorldModel no_compass(plain.world_model);  // without the compass there is nothing to try
  EXPECT_TRUE(torch::equal(no_compass->goalLatent(embed, warm, H).deter, no_compass->goalLatent(embed, warm).deter));
}

#include "dr_strategy/learn/world_model.hpp"

#include <algorithm>
#include <cmath>

#include "dr_strategy/core/error.hpp"

namespace drs::learn {

WmInputs toInputs(const core::ReplayBatch& b, const torch::Device& device) {
  const int64_t B = b.batch, T = b.length, S = b.image_size, A = b.action_dim;
  WmInputs in;
  // from_blob does not copy; clone() owns the memory before the batch goes away.
  in.image = torch::from_blob(const_cast<std::uint8_t*>(b.frames.data()), {B, T, S, S, 3}, torch::kUInt8)
                 .to(device, /*non_blocking=*/false, /*copy=*/true);
  in.action = torch::from_blob(const_cast<float*>(b.actions.data()), {B, T, A}, torch::kFloat32)
                  .to(device, false, true);
  in.is_first = torch::from_blob(const_cast<std::uint8_t*>(b.is_first.data()), {B, T}, torch::kUInt8)
                    .to(device, torch::kFloat32, false, true);
  if (b.state_dim >= 3) {  // stateVector(): x, y, yaw, ...
    std::vector<float> yaw(static_cast<std::size_t>(B * T));
    for (std::size_t i = 0; i < yaw.size(); ++i) yaw[i] = b.state[i * b.state_dim + 2];
    in.compass = compassOf(yaw, device).view({B, T, 2});
    in.compass_known = in.compass.abs().sum(-1).gt(0).to(torch::kFloat32);
  }
  return in;
}

torch::Tensor compassOf(const std::vector<float>& yaws, const torch::Device& device) {
  std::vector<float> v(2 * yaws.size(), 0.0f);
  for (std::size_t i = 0; i < yaws.size(); ++i)
    if (std::isfinite(yaws[i])) {
      v[2 * i] = std::cos(yaws[i]);
      v[2 * i + 1] = std::sin(yaws[i]);
    }
  return torch::from_blob(v.data(), {static_cast<int64_t>(yaws.size()), 2}, torch::kFloat32).to(device, false, true);
}

torch::Device parseDevice(const std::string& s) {
  try {
    torch::Device d(s);
    if (d.is_cuda() && !torch::cuda::is_available())
      throw core::ConfigError("device", "'" + s + "' requested but this libtorch has no usable CUDA");
    return d;
  } catch (const c10::Error&) {
    throw core::ConfigError("device", "not a torch device: '" + s + "'");
  }
}

WorldModelImpl::WorldModelImpl(const WorldModelConfig& c) : c_(c) {
  if (c.action_dim < 1)
    throw core::ConfigError("world_model.action_dim", "must be >= 1 (set from the data), got " +
                                                    std::to_string(c.action_dim));
  c.validate("world_model");
  encoder = register_module("encoder", ConvEncoder(c));
  rssm = register_module("rssm", Rssm(c.rssm, c.action_dim, c.postInputDim()));
  decoder = register_module("decoder", ConvDecoder(c));
  embed_head = register_module("embed_head", Mlp(c.featDim(), c.embedDim(), c.embed_head.layers, c.embed_head.units));
  if (c.inverse_scale > 0)
    inverse_head = register_module("inverse_head", Mlp(c.featDim() + c.rssm.stochDim(), c.action_dim, 2, 256));
  if (c.compass) compass_head = register_module("compass_head", Mlp(c.featDim(), 2, 2, 256));
}

RssmState WorldModelImpl::goalLatent(const torch::Tensor& embed, int warmup, int headings) {
  const int64_t B = embed.size(0);
  const bool search = c_.compass && headings > 0;
  const int64_t H = search ? headings : 1;
  auto e = H > 1 ? embed.repeat({H, 1}) : embed;  // [H * B, E], heading-major
  torch::Tensor compass;                           // none: zeros (the heading unknown)
  if (search) {
    auto yaw = torch::arange(H, embed.options()).mul(2 * M_PI / H).repeat_interleave(B);
    compass = torch::stack({yaw.cos(), yaw.sin()}, -1);
  }
  auto zero = torch::zeros({H * B, c_.action_dim}, embed.options());
  const auto in = postInput(e, compass);
  RssmState s = rssm->initial(H * B);
  for (int k = 0; k < std::max(1, warmup); ++k) {
    auto first = torch::full({H * B}, k == 0 ? 1.0f : 0.0f, embed.options());
    s = rssm->obsStep(s, zero, in, first, /*sample=*/false).post;
  }
  if (H == 1) return s;  // no search, or the one heading tried
  // Per goal, the heading whose posterior the embedding head reads back nearest the image's embedding.
  auto err = (embed_head->forward(rssm->feat(s)) - e).square().sum(-1).view({H, B});
  auto pick = err.argmin(0) * B + torch::arange(B, err.options().dtype(torch::kLong));  // [B] rows of s
  return {s.logits.index_select(0, pick), s.stoch.index_select(0, pick), s.deter.index_select(0, pick)};
}

torch::Tensor WorldModelImpl::postInput(const torch::Tensor& embed, const torch::Tensor& compass) const {
  if (!c_.compass) return embed;
  auto shape = embed.sizes().vec();
  shape.back() = 2;
  return torch::cat({embed, compass.defined() ? compass.reshape(shape).to(embed.dtype()) : torch::zeros(shape, embed.options())}, -1);
}

torch::Tensor WorldModelImpl::preprocess(const torch::Tensor& image) const {
  const int64_t S = c_.image_size;
  // [N, S, S, 3] viewed as NCHW is already channels-last: no copy until the float conversion.
  auto x = image.reshape({-1, S, S, 3}).permute({0, 3, 1, 2});
  return x.to(torch::kFloat32).mul_(1.0 / 255.0).sub_(0.5);
}

torch::Tensor WorldModelImpl::encoderInput(const torch::Tensor& x, int64_t B, int64_t T,
                                           const torch::Tensor& is_first) const {
  if (c_.encoder.frames == 1) return x;
  const int64_t S = x.size(-1);
  auto v = x.reshape({B, T, 3, S, S});
  auto prev = torch::cat({v.narrow(1, 0, 1), v.narrow(1, 0, T - 1)}, 1);
  if (is_first.defined()) prev = torch::where(is_first.reshape({B, T, 1, 1, 1}) > 0.5, v, prev);
  return torch::cat({prev, v}, 2).reshape({B * T, 6, S, S});
}

torch::Tensor WorldModelImpl::encode(const torch::Tensor& image, const torch::Tensor& is_first) {
  const int64_t B = image.size(0), T = image.size(1);
  return encoder->forward(encoderInput(preprocess(image), B, T, is_first)).view({B, T, -1});
}

torch::Tensor WorldModelImpl::decode(const torch::Tensor& feat) {
  auto lead = feat.sizes().vec();
  lead.pop_back();
  auto out = decoder->forward(feat.reshape({-1, feat.size(-1)}));
  lead.insert(lead.end(), {3, c_.image_size, c_.image_size});
  return out.reshape(lead);
}

torch::Tensor WorldModelImpl::inverseInput(const torch::Tensor& feat, const torch::Tensor& post_stoch) {
  const int64_t T = feat.size(1);
  return torch::cat({feat.narrow(1, 0, T - 1), post_stoch.narrow(1, 1, T - 1).flatten(-2)}, -1);
}

WmLoss WorldModelImpl::loss(const WmInputs& in, const RssmState* start) {
  WmLoss out;
  const int64_t B = in.image.size(0), T = in.image.size(1);
  auto target = preprocess(in.image);  // [B*T, 3, S, S]
  out.embed = encoder->forward(encoderInput(target, B, T, in.is_first)).view({B, T, -1});
  auto compass = in.compass;
  if (compass.defined() && c_.compass_dropout > 0 && is_training()) {
    // Whole sequences without a heading, as a goal image comes (the head still scores them).
    auto keep = torch::rand({B, 1, 1}, compass.options()).ge(c_.compass_dropout).to(compass.dtype());
    compass = compass * keep;
  }
  out.obs = rssm->observe(postInput(out.embed, compass), in.action, in.is_first, start);
  auto kl = RssmImpl::klLoss(out.obs.post, out.obs.prior, c_.kl, rssm->config().discrete);
  out.kl_loss = kl.loss;
  out.kl_value = kl.value.mean();
  out.feat = rssm->feat(out.obs.post);  // [B, T, F]
  auto flat = out.feat.flatten(0, 1);
  auto mean = decoder->forward(flat);
  // Per-frame 0.5 * sum of squared errors, averaged over frames (mse_loss is one fused kernel).
  out.image_loss = torch::mse_loss(mean, target.contiguous(torch::MemoryFormat::ChannelsLast),
                                   at::Reduction::Sum) * (0.5 / static_cast<double>(B * T));
  auto pred = embed_head->forward(c_.embed_head_grad ? flat : flat.detach());
  out.embed_loss = 0.5 * (pred - out.embed.flatten(0, 1).detach()).square().sum(-1).mean();
  out.total = c_.kl.scale * out.kl_loss + c_.image_scale * out.image_loss + c_.embed_scale * out.embed_loss;
  // The state as the prior predicts it: the deterministic state with the prior's class
  // probabilities in place of a sample, so that a loss on it reaches the dynamics directly.
  torch::Tensor prior_feat;
  if (c_.prior_image_scale > 0 || c_.prior_embed_scale > 0)
    prior_feat = torch::cat({rssm->expected(out.obs.prior.logits).flatten(-2), out.obs.prior.deter}, -1).flatten(0, 1);
  if (c_.prior_embed_scale > 0) {
    out.prior_embed_loss = 0.5 * (embed_head->forward(prior_feat) - out.embed.flatten(0, 1).detach()).square().sum(-1).mean();
    out.total = out.total + c_.prior_embed_scale * out.prior_embed_loss;
  }
  if (c_.prior_image_scale > 0) {
    out.prior_image_loss = torch::mse_loss(decoder->forward(prior_feat),
                                           target.contiguous(torch::MemoryFormat::ChannelsLast),
                                           at::Reduction::Sum) * (0.5 / static_cast<double>(B * T));
    out.total = out.total + c_.prior_image_scale * out.prior_image_loss;
  }
  if (c_.inverse_scale > 0 && T > 1) {
    // action[t] led from frame t - 1 to frame t (zeros, and no such step, at is_first). The head
    // reads the whole state before the step and only the stochastic part after it: the
    // deterministic state at t is computed from action[t] itself, so reading it would let the
    // head copy the action instead of asking the states for heading and position.
    auto pred = inverse_head->forward(inverseInput(out.feat, out.obs.post.stoch));
    auto keep = 1 - in.is_first.narrow(1, 1, T - 1);
    auto err = (pred - in.action.narrow(1, 1, T - 1)).square().sum(-1);
    out.inverse_loss = (err * keep).sum() / keep.sum().clamp_min(1.0);
    out.total = out.total + c_.inverse_scale * out.inverse_loss;
  }
  if (c_.compass) {
    // Unknown yaws (no state kept, NaN) are not scored.
    auto known = in.compass_known.defined() ? in.compass_known.flatten() : torch::zeros({B * T}, flat.options());
    auto target = in.compass.defined() ? in.compass.reshape({B * T, 2}) : torch::zeros({B * T, 2}, flat.options());
    auto err = 0.5 * (compass_head->forward(flat) - target).square().sum(-1);
    out.compass_loss = (err * known).sum() / known.sum().clamp_min(1.0);
    out.total = out.total + c_.compass_scale * out.compass_loss;
  }
  if (c_.kl.overshoot > 1 && T > 2) {
    out.overshoot_loss = overshootLoss(in, out.obs);
    out.total = out.total + c_.kl.overshoot_scale * out.overshoot_loss;
  }
  return out;
}

torch::Tensor WorldModelImpl::overshootLoss(const WmInputs& in, const RssmObservation& obs) {
  // Every posterior state t starts a prior rollout under actions t+1, t+2, ...; after d steps it
  // is compared with the posterior at t+d (stopped: only the dynamics and the start state learn).
  // Rollouts that would cross an is_first are masked. Step 1 is the paper's KL term already.
  const int64_t B = in.image.size(0), T = in.image.size(1);
  const int64_t D = std::min<int64_t>(c_.kl.overshoot, T - 1);
  const bool discrete = rssm->config().discrete;
  auto window = [&](const torch::Tensor& x, int64_t from, int64_t n) { return x.narrow(1, from, n).flatten(0, 1); };
  RssmState cur = obs.post;  // [B, n, ...]: the states d - 1 steps into each rollout
  auto valid = torch::ones({B, T}, in.is_first.options());
  torch::Tensor sum = torch::zeros({}, in.is_first.options()), count = torch::zeros({}, in.is_first.options());
  for (int64_t d = 1; d <= D; ++d) {
    const int64_t n = T - d;
    RssmState prev{window(cur.logits, 0, n), window(cur.stoch, 0, n), window(cur.deter, 0, n)};
    auto next = rssm->imgStep(prev, window(in.action, d, n));
    valid = valid.narrow(1, 0, n) * (1 - in.is_first.narrow(1, d, n));
    if (d >= 2) {
      auto target = window(obs.post.logits, d, n).detach();
      auto kl = discrete ? RssmImpl::kl(target, next.logits) : RssmImpl::klGaussian(target, next.logits);
      auto v = valid.flatten();
      sum = sum + (kl * v).sum();
      count = count + v.sum();
    }
    auto unflat = [&](const torch::Tensor& x) {
      auto shape = x.sizes().vec();
      shape[0] = n;
      shape.insert(shape.begin(), B);
      return x.reshape(shape);
    };
    cur = {unflat(next.logits), unflat(next.stoch), unflat(next.deter)};
  }
  return sum / count.clamp_min(1.0);
}

OpenLoop WorldModelImpl::openLoop(const WmInputs& in, int context, int horizon) {
  torch::NoGradGuard ng;
  if (context < 1 || in.image.size(1) < context + horizon)
    throw core::InvalidInput("openLoop: sequences of " + std::to_string(in.image.size(1)) +
                       " steps are shorter than context " + std::to_string(context) + " + horizon " +
                       std::to_string(horizon));
  const int64_t B = in.image.size(0), S = c_.image_size;
  auto ctx_img = in.image.narrow(1, 0, context);
  auto embed = encode(ctx_img, in.is_first.narrow(1, 0, context));
  auto compass = in.compass.defined() ? in.compass.narrow(1, 0, context) : torch::Tensor();
  auto obs = rssm->observe(postInput(embed, compass), in.action.narrow(1, 0, context),
                           in.is_first.narrow(1, 0, context), nullptr, /*sample=*/false);
  auto start = obs.post.at(context - 1);
  auto prior = rssm->imagineActions(start, in.action.narrow(1, context, horizon), /*sample=*/false);
  auto to01 = [&](const torch::Tensor& img, int64_t k) {
    return img.to(torch::kFloat32).div(255.0).permute({0, 1, 4, 2, 3}).reshape({B, k, 3, S, S});
  };
  OpenLoop o;
  o.truth = to01(in.image.narrow(1, context, horizon), horizon);
  o.context = to01(ctx_img, context);
  o.pred = (decode(rssm->feat(prior)) + 0.5).clamp(0, 1);
  o.recon = (decode(rssm->feat(obs.post)) + 0.5).clamp(0, 1);
  auto last = o.context.select(1, context - 1).unsqueeze(1);
  o.mse_model = (o.pred - o.truth).square().mean({0, 2, 3, 4});
  o.mse_copy = (last - o.truth).square().mean({0, 2, 3, 4});
  return o;
}

}  // namespace drs::learn

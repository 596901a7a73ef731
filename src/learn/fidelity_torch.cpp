#include "dr_strategy/learn/fidelity_torch.hpp"

#include <ATen/CPUGeneratorImpl.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <random>

#include "dr_strategy/core/error.hpp"

namespace drs::learn {

namespace {

constexpr double kPi = 3.14159265358979323846;

// [3, S, S] float in [0, 1] -> rgb8 image.
core::Image toImage(const torch::Tensor& chw) {
  auto t = chw.detach().cpu().clamp(0, 1).mul(255).round().to(torch::kUInt8).permute({1, 2, 0}).contiguous();
  core::Image im(static_cast<int>(t.size(1)), static_cast<int>(t.size(0)));
  std::memcpy(im.data.data(), t.data_ptr(), im.data.size());
  return im;
}

// Ground truth of a batch, [B, T, 3] (x, y, yaw); NaN where unknown.
torch::Tensor poses(const core::ReplayBatch& b) {
  auto st = torch::from_blob(const_cast<float*>(b.state.data()), {b.batch, b.length, b.state_dim}, torch::kFloat32);
  return st.narrow(2, 0, 3).clone();
}

torch::Tensor latent(RssmImpl& rssm, const RssmState& s, const std::string& input) {
  return input == "feat" ? rssm.feat(s) : s.deter;
}

// Mean absolute heading difference in degrees over [M] angles.
torch::Tensor headingError(const torch::Tensor& a, const torch::Tensor& b) {
  auto d = torch::atan2((a - b).sin(), (a - b).cos()).abs();
  return d * (180.0 / kPi);
}

}  // namespace

void PoseProbe::fit(int steps, std::uint64_t seed) {
  auto gen = at::detail::getDefaultCPUGenerator();
  torch::Tensor saved;
  {
    std::lock_guard<std::mutex> lock(gen.mutex());
    saved = gen.get_state();
  }
  torch::manual_seed(seed);
  const int64_t N = keys.size(0), D = keys.size(1);
  auto mean = keys.mean(0, true), std = keys.std(0, true, true).clamp_min(1e-3);
  auto xy = poses.narrow(1, 0, 2);
  auto xy_mean = xy.mean(0, true), xy_std = xy.std(0, true, true).clamp_min(1e-3);
  auto target = torch::cat({(xy - xy_mean) / xy_std, poses.select(1, 2).cos().unsqueeze(1),
                            poses.select(1, 2).sin().unsqueeze(1)}, 1);
  auto x = (keys - mean) / std;
  Mlp net(static_cast<int>(D), 4, 2, 256);
  net->to(keys.device());
  torch::optim::Adam opt(net->parameters(), torch::optim::AdamOptions(1e-3));
  {
    torch::AutoGradMode grad(true);
    for (int i = 0; i < steps; ++i) {
      auto idx = torch::randint(N, {std::min<int64_t>(256, N)}, torch::TensorOptions().dtype(torch::kLong).device(keys.device()));
      auto loss = (net->forward(x.index_select(0, idx)) - target.index_select(0, idx)).square().mean();
      opt.zero_grad();
      loss.backward();
      opt.step();
    }
  }
  net->eval();
  holder_ = net.ptr();
  mlp_ = [net, mean, std, xy_mean, xy_std](const torch::Tensor& q) mutable {
    torch::NoGradGuard ng;
    auto out = net->forward((q - mean) / std);
    auto pos = out.narrow(1, 0, 2) * xy_std + xy_mean;
    return torch::cat({pos, torch::atan2(out.select(1, 3), out.select(1, 2)).unsqueeze(1)}, 1);
  };
  std::lock_guard<std::mutex> lock(gen.mutex());
  gen.set_state(saved);
}

torch::Tensor PoseProbe::predict(const torch::Tensor& q) const {
  if (mlp_) return mlp_(q);
  auto d = (q.square().sum(-1, true) + keys.square().sum(-1).unsqueeze(0)) - 2.0 * torch::mm(q, keys.t());
  auto idx = std::get<1>(d.topk(std::min<int64_t>(k, keys.size(0)), -1, /*largest=*/false));  // [M, k]
  auto nb = poses.index_select(0, idx.flatten()).view({q.size(0), idx.size(1), 3});
  auto yaw = nb.select(2, 2);
  auto heading = torch::atan2(yaw.sin().mean(1), yaw.cos().mean(1));
  return torch::cat({nb.narrow(2, 0, 2).mean(1), heading.unsqueeze(1)}, 1);
}

void scorePoses(const PoseProbe& probe, const torch::Tensor& start, const torch::Tensor& imagined,
                const torch::Tensor& truth, int context, FidelityResult& r) {
  const int C = context;
  auto p0 = truth.select(1, C - 1);  // [B, 3] true pose at the context's end
  auto known0 = p0.isfinite().all(1);
  auto xyErr = [](const torch::Tensor& a, const torch::Tensor& b) { return (a.narrow(1, 0, 2) - b.narrow(1, 0, 2)).norm(2, 1); };
  {
    auto est = probe.predict(start);
    r.floor_pos = xyErr(est, p0).index({known0}).mean().item<double>();
    r.floor_yaw_deg = headingError(est.select(1, 2), p0.select(1, 2)).index({known0}).mean().item<double>();
  }
  for (auto& row : r.rows) {
    auto pk = truth.select(1, C + row.k - 1);
    auto ok = known0 & pk.isfinite().all(1);
    auto est = probe.predict(imagined.select(1, row.k - 1).contiguous());
    row.pos_error = xyErr(est, pk).index({ok}).mean().item<double>();
    row.yaw_error_deg = headingError(est.select(1, 2), pk.select(1, 2)).index({ok}).mean().item<double>();
    row.true_move = xyErr(pk, p0).index({ok}).mean().item<double>();
    row.share = row.true_move > 0 ? 1.0 - row.pos_error / row.true_move : 0.0;
  }
  r.has_pose = true;
}

FidelityResult measureFidelity(WorldModelImpl& model, const ReplayRange& probe, const ReplayRange& held,
                               const FidelitySpec& spec) {
  torch::NoGradGuard ng;
  const bool was_training = model.is_training();
  model.eval();
  if (spec.horizons.empty() || spec.context < 1)
    throw core::InvalidInput("fidelity: need a context >= 1 and at least one horizon");
  const int K = *std::max_element(spec.horizons.begin(), spec.horizons.end());
  if (*std::min_element(spec.horizons.begin(), spec.horizons.end()) < 1)
    throw core::InvalidInput("fidelity: horizons must be >= 1");
  if (spec.probe != "mlp" && spec.probe != "knn")
    throw core::InvalidInput("fidelity: probe must be mlp or knn, got '" + spec.probe + "'");
  const bool by_embed = spec.probe_input == "embed", by_pixels = spec.probe_input == "pixels";
  if (spec.probe_input != "deter" && spec.probe_input != "feat" && !by_embed && !by_pixels)
    throw core::InvalidInput("fidelity: probe input must be deter, feat, embed or pixels, got '" + spec.probe_input + "'");
  // Frames [B, T, S, S, 3] (0..255) as the probe reads them when it reads frames, not latents.
  auto frameKeys = [&](const torch::Tensor& frames) {
    if (by_embed) return model.encode(frames, torch::zeros({frames.size(0), frames.size(1)}, frames.options().dtype(torch::kFloat32)));
    return frames.to(torch::kFloat32).div(255.0).flatten(2);
  };
  const int C = spec.context, L = C + K;
  auto starts = fidelityStarts(held, L, spec.sequences);
  if (starts.empty())
    throw core::InvalidInput("fidelity: the held-out data (" + std::to_string(held.end - held.begin) +
                       " steps) has no window of " + std::to_string(L) + " steps without an episode start");
  const torch::Device dev = model.parameters().front().device();
  auto& rssm = *model.rssm;
  FidelityResult r;
  r.sequences = static_cast<int>(starts.size());
  r.strip_cols = L;

  // Held-out windows: observe the context, then imagine K steps under the recorded actions.
  core::ReplayBatch hb = held.buffer->gather(starts, L);
  auto in = toInputs(hb, dev);
  const int64_t B = hb.batch;
  auto embed = model.encode(in.image.narrow(1, 0, C), in.is_first.narrow(1, 0, C));
  auto obs = rssm.observe(model.postInput(embed, in.compass.defined() ? in.compass.narrow(1, 0, C) : torch::Tensor()),
                          in.action.narrow(1, 0, C), in.is_first.narrow(1, 0, C), nullptr, /*sample=*/false);
  auto start = obs.post.at(C - 1);
  auto prior = rssm.imagineActions(start, in.action.narrow(1, C, K), spec.sample);  // [B, K, ...]
  auto pred = (model.decode(rssm.feat(prior)) + 0.5).clamp(0, 1);                    // [B, K, 3, S, S]
  auto truth = in.image.to(torch::kFloat32).div(255.0).permute({0, 1, 4, 2, 3});      // [B, L, 3, S, S]
  auto last = truth.select(1, C - 1);
  for (int k : spec.horizons) {
    FidelityRow row;
    row.k = k;
    row.mse_model = (pred.select(1, k - 1) - truth.select(1, C + k - 1)).square().mean().item<double>();
    row.mse_copy = (last - truth.select(1, C + k - 1)).square().mean().item<double>();
    r.rows.push_back(row);
  }
  {
    auto recon = (model.decode(rssm.feat(obs.post)) + 0.5).clamp(0, 1);  // [B, C, 3, S, S]
    r.recon_mse = (recon.select(1, C - 1) - last).square().mean().item<double>();
    for (int b = 0; b < std::min<int64_t>(spec.strip_sequences, B); ++b) {
      for (int t = 0; t < L; ++t) r.strip.push_back(toImage(truth[b][t]));
      for (int t = 0; t < L; ++t) r.strip.push_back(toImage(t < C ? recon[b][t] : pred[b][t - C]));
    }
  }

  // Poses need ground truth in both ranges.
  const bool poses_known = hb.state_dim >= 3 && probe.buffer && probe.buffer->config().state_dim >= 3 &&
                           probe.end > probe.begin;
  if (!poses_known) {
    if (was_training) model.train();
    return r;
  }
  auto hp = poses(hb).to(dev);  // [B, L, 3]
  // The probe: posterior latents of random training windows (their first steps dropped: the
  // state has not yet taken in enough frames) with the poses of those steps.
  const int PL = std::max(C + 1, std::min<int>(50, static_cast<int>(probe.end - probe.begin)));
  const int warm = std::min(C, PL - 1);
  std::vector<torch::Tensor> keys, kp;
  int64_t have = 0;
  std::mt19937_64 rng(spec.seed * 7919 + 11);
  if (probe.end - probe.begin >= static_cast<std::uint64_t>(PL)) {
    std::uniform_int_distribution<std::uint64_t> pick(probe.begin, probe.end - PL);
    int tries = 0;
    while (have < spec.probe_states && tries++ < 4 * spec.probe_states / std::max(1, PL - warm) + 8) {
      std::vector<std::uint64_t> ps(32);
      for (auto& s : ps) s = pick(rng);
      core::ReplayBatch pb = probe.buffer->gather(ps, PL);
      auto pin = toInputs(pb, dev);
      auto z = (by_embed || by_pixels
                    ? frameKeys(pin.image)
                    : latent(rssm, rssm.observe(model.postInput(model.encode(pin.image, pin.is_first), pin.compass), pin.action, pin.is_first, nullptr, false).post,
                             spec.probe_input)).narrow(1, warm, PL - warm);
      auto p = poses(pb).to(dev).narrow(1, warm, PL - warm);
      z = z.reshape({-1, z.size(-1)});
      p = p.reshape({-1, 3});
      auto known = p.isfinite().all(1);
      keys.push_back(z.index({known}));
      kp.push_back(p.index({known}));
      have += keys.back().size(0);
    }
  }
  if (have == 0) {
    if (was_training) model.train();
    return r;
  }
  PoseProbe pr;
  pr.keys = torch::cat(keys).narrow(0, 0, std::min<int64_t>(have, spec.probe_states)).contiguous();
  pr.poses = torch::cat(kp).narrow(0, 0, pr.keys.size(0)).contiguous();
  pr.k = spec.probe_k;
  if (spec.probe == "mlp") pr.fit(spec.probe_steps, spec.seed);
  r.probe_states = static_cast<int>(pr.keys.size(0));
  if (by_embed || by_pixels) {
    // Frames, not latents: the last context frame, and the imagined frames (where the frames
    // the model draws place the agent), through the encoder or as pixels.
    auto drawn = pred.mul(255.0).permute({0, 1, 3, 4, 2});  // [B, K, S, S, 3] as replay frames
    auto seen = in.image.narrow(1, C - 1, 1);
    scorePoses(pr, frameKeys(seen).select(1, 0), frameKeys(drawn), hp, C, r);
  } else {
    scorePoses(pr, latent(rssm, start, spec.probe_input), latent(rssm, prior, spec.probe_input), hp, C, r);
    // The last context frame as a goal image: alone, from the initial state, its heading unknown.
    const RssmState g = model.goalLatent(embed.select(1, C - 1), spec.goal_warmup, spec.goal_headings);
    auto p0 = hp.select(1, C - 1);
    auto known = p0.isfinite().all(1);
    auto est = pr.predict(latent(rssm, g, spec.probe_input).contiguous());
    r.goal_pos = (est.narrow(1, 0, 2) - p0.narrow(1, 0, 2)).norm(2, 1).index({known}).mean().item<double>();
  }
  if (was_training) model.train();
  return r;
}

}  // namespace drs::learn

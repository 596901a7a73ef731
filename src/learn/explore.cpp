#include "dr_strategy/learn/explore.hpp"

#include <cmath>
#include <vector>

#include <ATen/Parallel.h>

namespace drs::learn {

EnsembleImpl::EnsembleImpl(int members, int in, int hidden, int out) {
  // Same init as torch::nn::Linear: U(-1/sqrt(fan_in), 1/sqrt(fan_in)).
  const double k1 = 1.0 / std::sqrt(in), k2 = 1.0 / std::sqrt(hidden);
  w1 = register_parameter("w1", torch::rand({members, in, hidden}) * 2 * k1 - k1);
  b1 = register_parameter("b1", torch::rand({members, 1, hidden}) * 2 * k1 - k1);
  w2 = register_parameter("w2", torch::rand({members, hidden, out}) * 2 * k2 - k2);
  b2 = register_parameter("b2", torch::rand({members, 1, out}) * 2 * k2 - k2);
}

torch::Tensor EnsembleImpl::forward(const torch::Tensor& x) {
  const int64_t m = w1.size(0), in = w1.size(1), hid = w1.size(2);
  // First layer of every member as one GEMM: [N, in] x [in, M H] -> [M, N, H].
  auto h = torch::matmul(x, w1.permute({1, 0, 2}).reshape({in, m * hid})).view({x.size(0), m, hid}).permute({1, 0, 2});
  h = torch::relu(h + b1);
  return torch::baddbmm(b2, h, w2);
}

torch::Tensor EnsembleImpl::loss(const torch::Tensor& x, const torch::Tensor& target) {
  return (forward(x) - target.unsqueeze(0)).pow(2).mean();
}

namespace {
// The disagreement of frozen members with its gradient to the input written out (CPU, float):
// r_n = 1 / (M E) sum_m |p_mn - mean_m p_mn|^2 with p_m = relu(x W1_m + b1_m) W2_m + b2_m.
// d r_n / d p_mn = 2 / (M E) (p_mn - mean) (the mean's own term sums to zero over members).
// Autograd's formula passes a [M, N, E] tensor through memory about twenty times (the bias,
// the ReLU, the mean, the difference, the square and each of their backwards); besides its four
// matrix products this makes three passes: the hidden layer's bias and ReLU, the predictions'
// bias and deviations, and the hidden gradient's scale and mask.
struct FrozenDisagreement : torch::autograd::Function<FrozenDisagreement> {
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& x, const torch::Tensor& w1,
                               const torch::Tensor& b1, const torch::Tensor& w2, const torch::Tensor& b2) {
    const int64_t m = w1.size(0), in = w1.size(1), hid = w1.size(2), E = w2.size(2), n = x.size(0);
    // Every member's hidden layer as one GEMM: [N, in] x [in, M H], members side by side.
    // The biases are added in the passes below: addmm's copy of a broadcast bias into its
    // output takes longer than the product's own pass over it.
    const auto w1c = w1.permute({1, 0, 2}).reshape({in, m * hid});
    auto h = torch::mm(x, w1c);  // [N, M H]
    const auto bias1 = b1.contiguous(), bias2 = b2.contiguous();
    const float* pb1 = bias1.data_ptr<float>();
    const float* pb2 = bias2.data_ptr<float>();
    float* ph = h.data_ptr<float>();
    const int64_t w = m * hid;
    at::parallel_for(0, n, 16, [&](int64_t lo, int64_t hi) {
      for (int64_t i = lo; i < hi; ++i)
        for (int64_t j = 0; j < w; ++j) ph[i * w + j] = std::max(ph[i * w + j] + pb1[j], 0.0f);
    });
    auto dev = torch::empty({m, n, E}, x.options());
    for (int64_t k = 0; k < m; ++k) {
      auto out = dev[k];
      at::mm_out(out, h.narrow(1, k * hid, hid), w2[k]);
    }
    auto r = torch::empty({n}, x.options());
    float* pd = dev.data_ptr<float>();
    float* pr = r.data_ptr<float>();
    const int64_t stride = n * E;  // from one member's prediction to the next's
    at::parallel_for(0, n, 16, [&](int64_t lo, int64_t hi) {
      std::vector<float> mean(E);
      for (int64_t i = lo; i < hi; ++i) {
        float* row = pd + i * E;
        std::fill(mean.begin(), mean.end(), 0.0f);
        for (int64_t k = 0; k < m; ++k)
          for (int64_t e = 0; e < E; ++e) mean[e] += (row[k * stride + e] += pb2[k * E + e]);
        for (int64_t e = 0; e < E; ++e) mean[e] /= static_cast<float>(m);
        double s = 0;
        for (int64_t k = 0; k < m; ++k)
          for (int64_t e = 0; e < E; ++e) {
            const float v = row[k * stride + e] - mean[e];
            row[k * stride + e] = v;  // the predictions become their deviations
            s += static_cast<double>(v) * v;
          }
        pr[i] = static_cast<float>(s / static_cast<double>(m * E));
      }
    });
    ctx->save_for_backward({h, dev, w1c, w2});
    return r;
  }
  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grad) {
    const auto saved = ctx->get_saved_variables();
    const auto &h = saved[0], &dev = saved[1], &w1c = saved[2], &w2 = saved[3];
    const int64_t m = w2.size(0), hid = w2.size(1), E = w2.size(2), n = h.size(0);
    auto gh = torch::empty({n, m * hid}, h.options());
    for (int64_t k = 0; k < m; ++k) {
      auto out = gh.narrow(1, k * hid, hid);
      at::mm_out(out, dev[k], w2[k].t());
    }
    // Each row's scale (its reward's gradient), the constant and the ReLU's mask in one pass.
    const auto g = (grad[0].contiguous() * (2.0 / static_cast<double>(m * E))).contiguous();
    const float* pg = g.data_ptr<float>();
    const float* ph = h.data_ptr<float>();
    float* po = gh.data_ptr<float>();
    const int64_t w = m * hid;
    at::parallel_for(0, n, 16, [&](int64_t lo, int64_t hi) {
      for (int64_t i = lo; i < hi; ++i) {
        const float s = pg[i];
        for (int64_t j = i * w; j < (i + 1) * w; ++j) po[j] = ph[j] > 0.0f ? s * po[j] : 0.0f;
      }
    });
    return {torch::mm(gh, w1c.t()), torch::Tensor(), torch::Tensor(), torch::Tensor(), torch::Tensor()};
  }
};
}  // namespace

torch::Tensor EnsembleImpl::disagreement(const torch::Tensor& x) {
  auto shape = x.sizes().vec();
  shape.pop_back();
  const auto flat = x.reshape({-1, x.size(-1)});
  const bool frozen = !torch::GradMode::is_enabled() ||
                      !(w1.requires_grad() || b1.requires_grad() || w2.requires_grad() || b2.requires_grad());
  if (frozen && fused && x.device().is_cpu() && x.scalar_type() == torch::kFloat32)
    return FrozenDisagreement::apply(flat.contiguous(), w1, b1, w2, b2).reshape(shape);
  auto pred = forward(flat);  // [M, N, E]
  // Population variance across members; written out because aten::var over the leading dim
  // of a [M, N, E] tensor is ~50x slower on CPU than these elementwise ops.
  auto dev = pred - pred.mean(0, true);
  return dev.pow(2).mean(0).mean(-1).reshape(shape);
}

TemporalDistanceImpl::TemporalDistanceImpl(int embed, int layers, int units) {
  net = register_module("net", Mlp(2 * embed, 1, layers, units));
}

torch::Tensor TemporalDistanceImpl::forward(const torch::Tensor& a, const torch::Tensor& b) {
  return net->forward(torch::cat({a, b}, -1)).squeeze(-1);
}

namespace {
// Index pairs into a flattened [rows, E] tensor, with their labels.
struct PairList {
  std::vector<int64_t> a, b;
  std::vector<float> label;
  void add(int64_t i, int64_t j, float l) {
    a.push_back(i);
    b.push_back(j);
    label.push_back(l);
  }
  TdPairs gather(const torch::Tensor& flat) const {
    auto opts = torch::TensorOptions().dtype(torch::kInt64);
    auto ia = torch::tensor(a, opts).to(flat.device()), ib = torch::tensor(b, opts).to(flat.device());
    return {flat.index_select(0, ia), flat.index_select(0, ib), torch::tensor(label).to(flat.device())};
  }
};
}  // namespace

TdPairs temporalDistancePairs(const torch::Tensor& traj, int positives, int negatives, std::mt19937_64& rng) {
  const int64_t steps = traj.size(0), n = traj.size(1), h = steps - 1;
  std::uniform_int_distribution<int64_t> ut(0, steps - 1), un(0, n - 1);
  PairList pl;  // flat indices t * n + trajectory
  for (int p = 0; p < positives; ++p) {
    int64_t i = ut(rng), j = ut(rng), k = un(rng);
    if (i > j) std::swap(i, j);
    pl.add(i * n + k, j * n + k, static_cast<float>(j - i) / h);
  }
  for (int q = 0; q < negatives && n > 1; ++q) {
    int64_t k = un(rng), m = un(rng);
    while (m == k) m = un(rng);
    const int64_t i = ut(rng) * n + k;
    pl.add(i, ut(rng) * n + m, static_cast<float>(h + 1) / h);
  }
  return pl.gather(traj.reshape({steps * n, traj.size(2)}));
}

TdPairs sequenceTdPairs(const torch::Tensor& seq, int horizon, int positives, int negatives, std::mt19937_64& rng) {
  const int64_t n = seq.size(0), steps = seq.size(1);
  std::uniform_int_distribution<int64_t> ut(0, steps - 1), un(0, n - 1);
  PairList pl;  // flat indices b * T + t
  for (int p = 0; p < positives; ++p) {
    const int64_t b = un(rng), t = ut(rng);
    std::uniform_int_distribution<int64_t> uk(0, std::min<int64_t>(horizon, steps - 1 - t));
    const int64_t k = uk(rng);
    pl.add(b * steps + t, b * steps + t + k, static_cast<float>(k) / horizon);
  }
  for (int q = 0; q < negatives && n > 1; ++q) {
    int64_t b = un(rng), c = un(rng);
    while (c == b) c = un(rng);
    const int64_t i = b * steps + ut(rng);
    pl.add(i, c * steps + ut(rng), static_cast<float>(horizon + 1) / horizon);
  }
  return pl.gather(seq.reshape({n * steps, seq.size(2)}));
}

namespace {
// The k-nearest mean distance of each point with its gradient written out (CPU, float), given
// the neighbours the blocked search found: forward and backward as loops over the M k pairs,
// without the [M, k, D] tensors (a gather, a difference, a norm and their backwards) that
// autograd would build. d r_i / d a_i = sum_j (a_i - a_j) / (k d_ij) and d r_i / d a_j the
// opposite, for the k neighbours j of i (a pair at distance 0 counts for nothing, as torch's norm).
struct KnnMean : torch::autograd::Function<KnnMean> {
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& points,
                               const torch::Tensor& idx) {
    // The neighbours' distances again, from the points (cdist's matrix-product form loses
    // precision between near points), accumulated in double.
    const auto a = points.contiguous(), id = idx.contiguous();
    const int64_t m = a.size(0), D = a.size(1), k = id.size(1);
    auto dist = torch::empty({m, k}, a.options());
    const float* pa = a.data_ptr<float>();
    const int64_t* pi = id.data_ptr<int64_t>();
    float* pd = dist.data_ptr<float>();
    at::parallel_for(0, m, 64, [&](int64_t lo, int64_t hi) {
      for (int64_t i = lo; i < hi; ++i)
        for (int64_t n = 0; n < k; ++n) {
          const float *ai = pa + i * D, *aj = pa + pi[i * k + n] * D;
          double s = 0;
          for (int64_t c = 0; c < D; ++c) {
            const double v = static_cast<double>(ai[c]) - aj[c];
            s += v * v;
          }
          pd[i * k + n] = static_cast<float>(std::sqrt(s));
        }
    });
    auto mean = dist.mean(-1) - 1e-4;
    ctx->save_for_backward({a, id, dist, mean});
    return mean.clamp_min(0.0);
  }
  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grad) {
    const auto saved = ctx->get_saved_variables();
    const auto a = saved[0].contiguous(), idx = saved[1].contiguous(), dist = saved[2].contiguous();
    const auto g = (grad[0] * (saved[3] >= 0).to(grad[0].dtype())).contiguous();
    const int64_t m = a.size(0), D = a.size(1), k = idx.size(1);
    auto out = torch::zeros_like(a);
    const float* pa = a.data_ptr<float>();
    const float* pd = dist.data_ptr<float>();
    const float* pg = g.data_ptr<float>();
    const int64_t* pi = idx.data_ptr<int64_t>();
    float* po = out.data_ptr<float>();
    for (int64_t i = 0; i < m; ++i) {
      const float gi = pg[i] / static_cast<float>(k);
      if (gi == 0.0f) continue;
      const float* ai = pa + i * D;
      float* oi = po + i * D;
      for (int64_t n = 0; n < k; ++n) {
        const float d = pd[i * k + n];
        if (!(d > 0.0f)) continue;
        const float w = gi / d;
        const int64_t j = pi[i * k + n];
        const float* aj = pa + j * D;
        float* oj = po + j * D;
        for (int64_t c = 0; c < D; ++c) {
          const float v = w * (ai[c] - aj[c]);
          oi[c] += v;
          oj[c] -= v;
        }
      }
    }
    return {out, torch::Tensor()};
  }
};
}  // namespace

torch::Tensor particleReward(const torch::Tensor& points, int k, int64_t rows) {
  const int64_t m = points.size(0);
  const int64_t kk = std::min<int64_t>(k + 1, m);
  if (rows <= 0 || rows >= m) {
    auto d = torch::cdist(points, points);
    auto nearest = std::get<0>(d.topk(kk, -1, /*largest=*/false, /*sorted=*/true));
    return (nearest.slice(-1, 1, kk).mean(-1) - 1e-4).clamp_min(0.0);  // drop the point itself
  }
  torch::Tensor idx;  // [M, kk - 1]: each point's neighbours, nearest first, itself dropped
  {
    torch::NoGradGuard ng;
    const auto p = points.detach();
    // Ranked by |b|^2 - 2 a.b, the squared distance less the row's own |a|^2: one matrix
    // product per block, no square root, and no bias either ([a, 1] . [-2 b, |b|^2]: addmm's
    // copy of a broadcast |b|^2 into each block took twice as long as the product).
    const auto ones = torch::ones({m, 1}, p.options());
    const auto a1 = torch::cat({p, ones}, 1);                                // [M, D + 1]
    const auto b1 = torch::cat({p * -2.0, p.pow(2).sum(-1, true)}, 1).t();  // [D + 1, M]
    std::vector<torch::Tensor> parts;
    for (int64_t r = 0; r < m; r += rows) {
      auto d = torch::mm(a1.narrow(0, r, std::min(rows, m - r)), b1);
      parts.push_back(std::get<1>(d.topk(kk, -1, /*largest=*/false, /*sorted=*/true)).narrow(1, 1, kk - 1));
    }
    idx = torch::cat(parts, 0);
  }
  if (points.device().is_cpu() && points.scalar_type() == torch::kFloat32 && kk > 1) return KnnMean::apply(points, idx);
  const int64_t D = points.size(1);
  auto neighbours = points.index_select(0, idx.reshape({-1})).view({m, kk - 1, D});
  auto nearest = (neighbours - points.unsqueeze(1)).norm(2, -1);  // [M, kk - 1]
  return (nearest.mean(-1) - 1e-4).clamp_min(0.0);
}

torch::Tensor shiftTime(const torch::Tensor& x, int offset) {
  const int64_t t = x.size(1);
  return torch::roll(x, {-(offset % t)}, {1});
}

}  // namespace drs::learn

#include "dr_strategy/learn/landmarks.hpp"

#include "dr_strategy/learn/layers.hpp"

namespace drs::learn {

LnMlpImpl::LnMlpImpl(int in, int out, int layers, int units) {
  linears_ = register_module("linears", torch::nn::ModuleList());
  norms_ = register_module("norms", torch::nn::ModuleList());
  int last = in;
  for (int i = 0; i < layers; ++i) {
    linears_->push_back(torch::nn::Linear(last, units));
    norms_->push_back(torch::nn::LayerNorm(torch::nn::LayerNormOptions({units})));
    last = units;
  }
  out_ = register_module("out", torch::nn::Linear(last, out));
}

torch::Tensor LnMlpImpl::forward(torch::Tensor x) {
  for (size_t i = 0; i < linears_->size(); ++i)
    x = torch::elu(norms_[i]->as<torch::nn::LayerNorm>()->forward(linears_[i]->as<torch::nn::Linear>()->forward(x)));
  return out_->forward(x);
}

LandmarksImpl::LandmarksImpl(const LandmarkSpec& s) : s_(s) {
  encoder = register_module("encoder", LnMlp(s.deter, s.code_dim, s.layers, s.units));
  decoder = register_module("decoder", LnMlp(s.code_dim, s.deter, s.layers, s.units));
  codebook = register_buffer("codebook", torch::randn({s.codes, s.code_dim}));
  ema_count = register_buffer("ema_count", torch::ones({s.codes}));
  ema_sum = register_buffer("ema_sum", codebook.clone());
  used_ = register_buffer("used", torch::zeros({s.codes}, torch::kInt64));
}

namespace {
// Squared distances [M, N] between rows of a [M, K] and b [N, K].
torch::Tensor sqdist(const torch::Tensor& a, const torch::Tensor& b) {
  return a.pow(2).sum(-1, true) - 2 * torch::matmul(a, b.t()) + b.pow(2).sum(-1).unsqueeze(0);
}
}  // namespace

LandmarkOut LandmarksImpl::forward(const torch::Tensor& deter) {
  LandmarkOut o;
  o.z = encoder->forward(deter);
  {
    torch::NoGradGuard ng;
    o.index = sqdist(o.z, codebook).argmin(-1);
  }
  auto q = codebook.index_select(0, o.index);
  o.zq = o.z + (q - o.z).detach();
  o.recon = decoder->forward(o.zq);
  o.recon_mse = (o.recon - deter.detach()).pow(2).mean();
  o.loss = o.recon_mse + s_.commit * (o.z - q.detach()).pow(2).mean();
  return o;
}

torch::Tensor LandmarksImpl::assign(const torch::Tensor& deter) {
  torch::NoGradGuard ng;
  return sqdist(encoder->forward(deter), codebook).argmin(-1);
}

void LandmarksImpl::emaUpdate(const torch::Tensor& z_in, const torch::Tensor& index) {
  torch::NoGradGuard ng;
  auto z = z_in.detach();
  auto onehot = oneHot(index, s_.codes, z.options());  // [M, N]
  auto counts = onehot.sum(0);
  ema_count.mul_(s_.decay).add_(counts, 1 - s_.decay);
  ema_sum.mul_(s_.decay).add_(torch::matmul(onehot.t(), z), 1 - s_.decay);
  auto n = ema_count.sum();
  auto smoothed = (ema_count + s_.eps) / (n + s_.codes * s_.eps) * n;
  codebook.copy_(ema_sum / smoothed.unsqueeze(1));
  used_.add_(counts.to(torch::kInt64));
}

int LandmarksImpl::resample(const torch::Tensor& z_in, std::mt19937_64& rng) {
  torch::NoGradGuard ng;
  auto z = z_in.detach();
  auto dead = (used_ == 0).nonzero().squeeze(-1);
  const int64_t n_dead = dead.size(0);
  if (n_dead > 0 && z.size(0) > 0) {
    // Probability proportional to each output's distance to its nearest code.
    auto d = std::get<0>(sqdist(z, codebook).min(-1)).clamp_min(0).sqrt().to(torch::kCPU).to(torch::kDouble).contiguous();
    std::vector<double> w(d.data_ptr<double>(), d.data_ptr<double>() + d.numel());
    double total = 0;
    for (double v : w) total += v;
    if (!(total > 0)) std::fill(w.begin(), w.end(), 1.0);
    std::discrete_distribution<int64_t> pick(w.begin(), w.end());
    auto dead_cpu = dead.to(torch::kCPU);
    for (int64_t i = 0; i < n_dead; ++i) {
      int64_t code = dead_cpu[i].item<int64_t>();
      auto src = z[pick(rng)];
      codebook[code].copy_(src);
      ema_sum[code].copy_(src);
      ema_count[code].fill_(1.0);
    }
  }
  used_.zero_();
  return static_cast<int>(n_dead);
}

torch::Tensor LandmarksImpl::landmarkDeters() {
  torch::NoGradGuard ng;
  return decoder->forward(codebook);
}

}  // namespace drs::learn

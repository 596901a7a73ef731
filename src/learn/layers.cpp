#include "dr_strategy/learn/layers.hpp"

namespace drs::learn {

namespace F = torch::nn::functional;

torch::Tensor linear(const torch::Tensor& x, const torch::Tensor& w, const torch::Tensor& b) {
  if (x.dim() != 2 || x.size(0) != 1) return F::linear(x, w, b);
  auto y = b.defined() ? torch::addmv(b, w, x[0]) : torch::mv(w, x[0]);
  return y.unsqueeze(0);
}

torch::Tensor linear(const torch::Tensor& x, const torch::nn::Linear& l) { return linear(x, l->weight, l->bias); }

torch::Tensor addmm(const torch::Tensor& c, const torch::Tensor& x, const torch::Tensor& m) {
  if (x.dim() != 2 || x.size(0) != 1) return torch::addmm(c, x, m);
  // c is [1, n] or [n] (broadcast): the result keeps addmm's [1, n].
  return torch::addmv(c.reshape({-1}), m.t(), x[0]).unsqueeze(0);
}

MlpImpl::MlpImpl(int in, int out, int layers, int units) {
  hidden_ = register_module("hidden", torch::nn::ModuleList());
  int last = in;
  for (int i = 0; i < layers; ++i) {
    hidden_->push_back(torch::nn::Linear(last, units));
    last = units;
  }
  out_ = register_module("out", torch::nn::Linear(last, out));
}

torch::Tensor MlpImpl::forward(const torch::Tensor& x) {
  torch::Tensor h = x;
  for (const auto& l : *hidden_) {
    const auto* lin = l->as<torch::nn::Linear>();
    h = torch::elu(linear(h, lin->weight, lin->bias));
  }
  return linear(h, out_);
}

GruCellImpl::GruCellImpl(int in, int size, double update_bias)
    : in_(in), size_(size), update_bias_(update_bias) {
  layer_ = register_module("layer", torch::nn::Linear(in + size, 3 * size));
  norm_ = register_module("norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({3 * size})));
}

torch::Tensor GruCellImpl::forward(const torch::Tensor& x, const torch::Tensor& h) {
  return forwardProjected(linear(x, layer_->weight.narrow(1, 0, in_), torch::Tensor()), h);
}

torch::Tensor GruCellImpl::hiddenWeightT() const { return layer_->weight.narrow(1, in_, size_).t(); }

torch::Tensor GruCellImpl::forwardProjected(const torch::Tensor& xw, const torch::Tensor& h) {
  return forwardProjected(xw, h, hiddenWeightT());
}

torch::Tensor GruCellImpl::forwardProjected(const torch::Tensor& xw, const torch::Tensor& h,
                                            const torch::Tensor& w_h_t) {
  // parts = W_x x + W_h h + b, without concatenating [x, h].
  auto parts = learn::addmm(xw + layer_->bias, h, w_h_t);
  parts = norm_->forward(parts);
  auto chunks = parts.chunk(3, -1);
  auto reset = torch::sigmoid(chunks[0]);
  auto cand = torch::tanh(reset * chunks[1]);
  auto update = torch::sigmoid(chunks[2] + update_bias_);
  return update * cand + (1 - update) * h;
}

ConvEncoderImpl::ConvEncoderImpl(const WorldModelConfig& c) {
  convs_ = register_module("convs", torch::nn::ModuleList());
  int in = 3 * c.encoder.frames;
  for (std::size_t i = 0; i < c.encoder.kernels.size(); ++i) {
    const int out = c.encoder.depth << i;
    convs_->push_back(torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, c.encoder.kernels[i]).stride(2)));
    in = out;
  }
  toChannelsLast(*this);
}

torch::Tensor ConvEncoderImpl::forward(const torch::Tensor& image) {
  torch::Tensor x = image.contiguous(torch::MemoryFormat::ChannelsLast);
  for (const auto& l : *convs_) x = torch::elu(l->as<torch::nn::Conv2d>()->forward(x));
  // Flatten in NCHW order (channel-major) so the embedding layout does not depend on strides.
  return x.contiguous().flatten(1);
}

ConvDecoderImpl::ConvDecoderImpl(const WorldModelConfig& c)
    : subpixel_(c.decoder.kind == "subpixel"), linear_start_(c.decoder.linear_start), kernels_(c.decoder.kernels) {
  const int n = static_cast<int>(kernels_.size());
  // With a linear start the first layer is in_ itself: feature -> kernels[0]^2 positions.
  in_channels_ = linear_start_ ? c.decoder.layerChannels(0, n) : 32 * c.decoder.depth;
  const int in_side = linear_start_ ? kernels_[0] : 1;
  in_ = register_module("linear_in", torch::nn::Linear(c.featDim(), in_channels_ * in_side * in_side));
  layers_ = register_module("layers", torch::nn::ModuleList());
  int prev = in_channels_;
  for (int i = linear_start_ ? 1 : 0; i < n; ++i) {
    const int out = c.decoder.layerChannels(i, n);
    if (subpixel_)
      layers_->push_back(torch::nn::Conv2d(torch::nn::Conv2dOptions(prev, 4 * out, 3).padding(2)));
    else
      layers_->push_back(torch::nn::ConvTranspose2d(
          torch::nn::ConvTranspose2dOptions(prev, out, kernels_[i]).stride(2)));
    prev = out;
  }
  toChannelsLast(*this);
}

torch::Tensor ConvDecoderImpl::forward(const torch::Tensor& feat) {
  const auto n = static_cast<int>(kernels_.size());
  const int first = linear_start_ ? 1 : 0;
  const int64_t in_side = linear_start_ ? kernels_[0] : 1;
  torch::Tensor x = in_->forward(feat).view({-1, in_channels_, in_side, in_side});
  if (linear_start_ && n > 1) x = torch::elu(x);  // the first layer's activation
  x = x.contiguous(torch::MemoryFormat::ChannelsLast);
  for (int i = first; i < n; ++i) {
    const auto& l = (*layers_)[i - first];
    const int64_t side = x.size(2);
    if (subpixel_) {
      // 3x3 conv with padding 2 gives side + 2 positions per output phase; the 2x2 phases
      // interleaved are a (side - 1) * 2 + 6 map, cropped to the transposed conv's output.
      x = subpixelShuffle(l->as<torch::nn::Conv2d>()->forward(x));
      const int64_t o = (side - 1) * 2 + kernels_[i];
      if (o != x.size(2)) x = x.narrow(2, 0, o).narrow(3, 0, o);
    } else {
      const auto& tc = l->as<torch::nn::ConvTranspose2d>();
      x = transposedConvStride2(x, tc->weight, tc->bias);
    }
    if (i + 1 < n) x = torch::elu(x);
  }
  return x;
}

torch::Tensor transposedConvStride2(const torch::Tensor& x, const torch::Tensor& weight, const torch::Tensor& bias) {
  // Output pixel 2m + p of a stride-2 transposed conv is sum_q x[m - q] W[p + 2q]: for each
  // phase p (per axis) a plain correlation of x with the sub-kernel W[p + 2q], flipped, over a
  // "full" padding of K - 1, K = ceil(k / 2). The four phases become one conv with 4 Cout
  // output channels (the sub-kernels padded with zeros to K x K), interleaved by the
  // sub-pixel shuffle and cropped. CPU convolutions take a fast path; ConvTranspose2d takes
  // im2col. Every weight is used exactly once, so gradients are those of the transposed conv.
  const int64_t cin = weight.size(0), cout = weight.size(1), k = weight.size(2), K = (k + 1) / 2;
  auto w = torch::constant_pad_nd(weight, {0, 2 * K - k, 0, 2 * K - k})  // [Cin, Cout, 2K, 2K]
               .reshape({cin, cout, K, 2, K, 2})                          // j = 2q + p
               .flip({2, 4})                                               // correlation: a = K-1-q
               .permute({1, 3, 5, 0, 2, 4})                                // [Cout, py, px, Cin, a, b]
               .reshape({cout * 4, cin, K, K})
               .contiguous(torch::MemoryFormat::ChannelsLast);
  auto b = bias.defined() ? bias.repeat_interleave(4) : torch::Tensor();
  auto y = subpixelShuffle(torch::conv2d(x, w, b, /*stride=*/1, /*padding=*/K - 1));
  const int64_t oh = (x.size(2) - 1) * 2 + k, ow = (x.size(3) - 1) * 2 + k;
  if (y.size(2) != oh || y.size(3) != ow) y = y.narrow(2, 0, oh).narrow(3, 0, ow);
  return y;
}

torch::Tensor subpixelShuffle(const torch::Tensor& x) {
  // Channel c * 4 + p * 2 + q of input pixel (m, n) goes to output pixel (2m + p, 2n + q) of
  // channel c (pixel_shuffle's order). On channels-last memory [N, H, W, C, 2, 2] this is one
  // permuted copy to [N, H, 2, W, 2, C]; torch::pixel_shuffle takes a much slower path there.
  const int64_t N = x.size(0), C4 = x.size(1), H = x.size(2), W = x.size(3), C = C4 / 4;
  auto nhwc = x.permute({0, 2, 3, 1});  // a view when x is channels-last
  auto out = nhwc.reshape({N, H, W, C, 2, 2}).permute({0, 1, 4, 2, 5, 3}).reshape({N, 2 * H, 2 * W, C});
  return out.permute({0, 3, 1, 2});  // NCHW sizes, channels-last strides
}

torch::Tensor oneHot(const torch::Tensor& index, int64_t classes, const torch::TensorOptions& options) {
  auto shape = index.sizes().vec();
  shape.push_back(classes);
  return torch::zeros(shape, options.device(index.device()).requires_grad(false))
      .scatter_(-1, index.unsqueeze(-1), 1.0);
}

void toChannelsLast(torch::nn::Module& m) {
  torch::NoGradGuard ng;
  for (auto& p : m.parameters())
    if (p.dim() == 4) p.set_data(p.contiguous(torch::MemoryFormat::ChannelsLast));
}

std::int64_t countParameters(const torch::nn::Module& m) {
  std::int64_t n = 0;
  for (const auto& p : m.parameters()) n += p.numel();
  return n;
}

}  // namespace drs::learn

#pragma once
// Building blocks of the world model and the agent: MLP, LayerNorm GRU cell, conv encoder and
// decoder. Shapes: N = any number of leading batch dims unless stated; images are float NCHW in
// [-0.5, 0.5] (x / 255 - 0.5), stored channels-last for oneDNN.
#include <torch/torch.h>

#include "dr_strategy/learn/config.hpp"

namespace drs::learn {

/// x W^T + b, as torch::nn::functional::linear, for x [B, in]. A single row (acting: batch 1) is
/// a matrix-vector product: BLAS's gemm on one row is 3-6x slower than its gemv (measured with
/// libtorch 1.13 + OpenBLAS, one thread: 76 us against 25 us for 456 -> 400). The same function
/// up to float rounding; autograd works through either.
torch::Tensor linear(const torch::Tensor& x, const torch::Tensor& w, const torch::Tensor& b);
/// The same for a torch::nn::Linear.
torch::Tensor linear(const torch::Tensor& x, const torch::nn::Linear& l);
/// c + x m, as torch::addmm, for x [B, k] and m [k, n]: one row as a matrix-vector product.
torch::Tensor addmm(const torch::Tensor& c, const torch::Tensor& x, const torch::Tensor& m);

/// `layers` x (Linear(units) + ELU), then Linear(out). forward: [N..., in] -> [N..., out].
class MlpImpl : public torch::nn::Module {
 public:
  /// An MLP from `in` to `out` features with `layers` hidden ELU layers of `units`.
  MlpImpl(int in, int out, int layers, int units);
  /// [N..., in] -> [N..., out]
  torch::Tensor forward(const torch::Tensor& x);

 private:
  torch::nn::ModuleList hidden_;
  torch::nn::Linear out_{nullptr};
};
TORCH_MODULE(Mlp);

/// GRU cell with LayerNorm on the gates (DreamerV2): parts = LN(W [x, h] + b), split into
/// reset r, candidate c, update u; c = tanh(sigmoid(r) * c); u = sigmoid(u + update_bias);
/// h' = u * c + (1 - u) * h.
class GruCellImpl : public torch::nn::Module {
 public:
  /// Input of `in` features, state of `size`.
  GruCellImpl(int in, int size, double update_bias);
  /// x [B, in], h [B, size] -> h' [B, size]
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& h);
  /// Same with the input part of the gate pre-activation given: xw = x W_x^T, [B, 3 size].
  torch::Tensor forwardProjected(const torch::Tensor& xw, const torch::Tensor& h);
  /// Same with the state part of the weight given too: w_h_t = hiddenWeightT(). A loop over steps
  /// takes it once, so that the weight's gradient is narrowed back once, not once per step.
  torch::Tensor forwardProjected(const torch::Tensor& xw, const torch::Tensor& h, const torch::Tensor& w_h_t);
  /// W_h^T: the state columns of the gate layer's weight, transposed, [size, 3 size] (a view).
  torch::Tensor hiddenWeightT() const;
  /// The fused gate layer, weight [3 size, in + size] (input columns first).
  torch::nn::Linear& layer() { return layer_; }

 private:
  int in_, size_;
  double update_bias_;
  torch::nn::Linear layer_{nullptr};
  torch::nn::LayerNorm norm_{nullptr};
};
TORCH_MODULE(GruCell);

/// DreamerV2 conv encoder: stride-2 valid convs (kernels from config), ELU after each, channels
/// depth * 2^i, flattened. forward: image [N, 3, S, S] -> [N, embedDim()].
class ConvEncoderImpl : public torch::nn::Module {
 public:
  /// Layers from `c.encoder`; input side c.image_size.
  explicit ConvEncoderImpl(const WorldModelConfig& c);
  /// [N, 3, S, S] float -> [N, embed]
  torch::Tensor forward(const torch::Tensor& image);

 private:
  torch::nn::ModuleList convs_;
};
TORCH_MODULE(ConvEncoder);

/// DreamerV2 conv decoder: Linear(feat -> 32 depth) to a 1x1 map, then stride-2 upsampling
/// layers (transposed convs, or sub-pixel convs of the same output size, see DecoderConfig) with
/// ELU between. forward: feat [N, F] -> image mean [N, 3, S, S] (unit-variance Gaussian).
class ConvDecoderImpl : public torch::nn::Module {
 public:
  /// Layers from `c.decoder`; input c.featDim() features.
  explicit ConvDecoderImpl(const WorldModelConfig& c);
  /// [N, F] -> [N, 3, S, S]
  torch::Tensor forward(const torch::Tensor& feat);

 private:
  bool subpixel_, linear_start_;
  int in_channels_;  ///< channels of the map that in_ produces
  std::vector<int> kernels_;
  torch::nn::Linear in_{nullptr};
  torch::nn::ModuleList layers_;
};
TORCH_MODULE(ConvDecoder);

/// ConvTranspose2d with stride 2 and no padding: x [N, Cin, H, W], weight [Cin, Cout, k, k]
/// (square), bias [Cout] or undefined -> [N, Cout, 2(H-1) + k, 2(W-1) + k]. The same function
/// and gradients as torch's, computed as one conv over the four output phases (faster on CPU).
torch::Tensor transposedConvStride2(const torch::Tensor& x, const torch::Tensor& weight, const torch::Tensor& bias);

/// pixel_shuffle(x, 2) for channels-last x [N, 4C, H, W] -> [N, C, 2H, 2W] (channels-last).
torch::Tensor subpixelShuffle(const torch::Tensor& x);

/// One-hot rows: index [...] (int64, each in [0, classes)) -> [..., classes] of `options`'s
/// dtype on the index's device, by one scatter into zeros (F::one_hot builds int64 rows, reads
/// the index's min and max, then converts). Same values as F::one_hot(index, classes).to(dtype).
torch::Tensor oneHot(const torch::Tensor& index, int64_t classes, const torch::TensorOptions& options);

/// Moves the 4-d weights of `m` to channels-last so convs take oneDNN's fast path.
void toChannelsLast(torch::nn::Module& m);

/// Number of trainable scalars of `m`.
std::int64_t countParameters(const torch::nn::Module& m);

}  // namespace drs::learn

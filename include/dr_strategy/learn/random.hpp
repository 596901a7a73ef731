// Per-thread random streams and thread counts for learning phases that run side by side.
#pragma once

#include <torch/torch.h>

#include <cstdint>

namespace drs::learn {

/// While alive, the torch draws that learn code makes on this thread (RSSM samples, actor noise,
/// index draws) come from a CPU generator seeded with `seed`, not from torch's global one. Two
/// phases on two threads then draw the same numbers whatever the interleaving. Scopes nest.
class GeneratorScope {
 public:
  explicit GeneratorScope(std::uint64_t seed);
  ~GeneratorScope();
  GeneratorScope(const GeneratorScope&) = delete;
  GeneratorScope& operator=(const GeneratorScope&) = delete;

 private:
  c10::optional<at::Generator> prev_;
};

/// Uniform [0, 1) / standard normal draws shaped like x (CPU tensors use the GeneratorScope's generator).
torch::Tensor uniformLike(const torch::Tensor& x);
torch::Tensor normalLike(const torch::Tensor& x);
/// n integers uniform in [0, high), int64, on `device`.
torch::Tensor randomIndex(int64_t high, int64_t n, const torch::Device& device);

/// While alive, parallel torch and BLAS work started from this thread uses `n` threads (the
/// OpenMP setting is per thread; torch's process-wide default is left alone).
class IntraOpThreads {
 public:
  explicit IntraOpThreads(int n);
  ~IntraOpThreads();
  IntraOpThreads(const IntraOpThreads&) = delete;
  IntraOpThreads& operator=(const IntraOpThreads&) = delete;

 private:
  int prev_;
};

}  // namespace drs::learn

#include "dr_strategy/learn/random.hpp"

#include <ATen/CPUGeneratorImpl.h>
#include <ATen/Parallel.h>
#include <omp.h>

namespace drs::learn {

namespace {
thread_local c10::optional<at::Generator> current;

// A generator only serves tensors on its own device; elsewhere torch's default is used.
c10::optional<at::Generator> generatorFor(const torch::Device& d) {
  return d.is_cpu() ? current : c10::nullopt;
}
}  // namespace

GeneratorScope::GeneratorScope(std::uint64_t seed) : prev_(current) {
  current = at::detail::createCPUGenerator(seed);
}

GeneratorScope::~GeneratorScope() { current = prev_; }

torch::Tensor uniformLike(const torch::Tensor& x) {
  return at::rand(x.sizes(), generatorFor(x.device()), x.options());
}

torch::Tensor normalLike(const torch::Tensor& x) {
  return at::randn(x.sizes(), generatorFor(x.device()), x.options());
}

torch::Tensor randomIndex(int64_t high, int64_t n, const torch::Device& device) {
  return at::randint(high, {n}, generatorFor(device), torch::TensorOptions().dtype(torch::kInt64).device(device));
}

IntraOpThreads::IntraOpThreads(int n) {
  at::internal::lazy_init_num_threads();  // else torch's first parallel op here resets it
  prev_ = omp_get_max_threads();
  omp_set_num_threads(n);
}

IntraOpThreads::~IntraOpThreads() { omp_set_num_threads(prev_); }

}  // namespace drs::learn

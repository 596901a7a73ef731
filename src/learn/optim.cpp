#include "dr_strategy/learn/optim.hpp"

#include <cmath>

#include "dr_strategy/core/error.hpp"

namespace drs::learn {

ModelOptimizer::ModelOptimizer(std::vector<torch::Tensor> params, const OptimConfig& c, std::string name)
    : params_(std::move(params)), c_(c), name_(std::move(name)) {
  adam_ = std::make_unique<torch::optim::Adam>(params_, torch::optim::AdamOptions(c.lr).eps(c.eps));
}

StepResult ModelOptimizer::step(const torch::Tensor& loss) {
  StepResult r;
  adam_->zero_grad();
  r.loss = loss.item<double>();
  if (!std::isfinite(r.loss)) {
    ++skipped_;
    r.grad_norm = NAN;
    return r;
  }
  loss.backward();
  // clip_grad_norm_ returns the norm before clipping; with a non-finite norm it would poison the
  // parameters, so check first with the clip disabled (max_norm = inf) when clip is 0.
  const double max_norm = c_.clip > 0 ? c_.clip : INFINITY;
  r.grad_norm = torch::nn::utils::clip_grad_norm_(params_, max_norm);
  if (!std::isfinite(r.grad_norm)) {
    adam_->zero_grad();
    ++skipped_;
    return r;
  }
  if (c_.wd > 0) {
    torch::NoGradGuard ng;
    for (auto& p : params_) p.mul_(1.0 - c_.wd);
  }
  adam_->step();
  ++applied_;
  r.applied = true;
  return r;
}

void ModelOptimizer::save(torch::serialize::OutputArchive& ar) const {
  torch::serialize::OutputArchive adam;
  adam_->save(adam);
  ar.write("adam", adam);
  ar.write("skipped", torch::tensor(skipped_));
  ar.write("applied", torch::tensor(applied_));
  ar.write("num_params", torch::tensor(static_cast<std::int64_t>(params_.size())));
}

void ModelOptimizer::load(torch::serialize::InputArchive& ar) {
  torch::Tensor n, s, a;
  ar.read("num_params", n);
  if (n.item<std::int64_t>() != static_cast<std::int64_t>(params_.size()))
    throw core::DataError("optimizer '" + name_ + "': checkpoint has " + std::to_string(n.item<std::int64_t>()) +
                    " parameter tensors, the model has " + std::to_string(params_.size()));
  torch::serialize::InputArchive adam;
  ar.read("adam", adam);
  adam_->load(adam);
  ar.read("skipped", s);
  ar.read("applied", a);
  skipped_ = s.item<std::int64_t>();
  applied_ = a.item<std::int64_t>();
}

}  // namespace drs::learn

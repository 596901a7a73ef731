#include "dr_strategy/agent/highway.hpp"

#include "dr_strategy/learn/explore.hpp"
#include "dr_strategy/learn/layers.hpp"
#include "dr_strategy/learn/random.hpp"

namespace drs::agent {

Highway::Highway(const AgentConfig& cfg, const learn::ActorCriticSpec& spec, int landmarks, torch::Device device)
    : cfg_(cfg.highway), N_(landmarks), device_(device), ac_("highway", spec, device) {}

std::map<std::string, double> Highway::learn(const ImagineBatch& b, const torch::Tensor& assignment,
                                             const torch::Tensor& landmark_deters, std::uint64_t seed) {
  learn::GeneratorScope gen(seed);
  const int H = b.horizon;
  const std::int64_t n = b.sel.size(0), D = landmark_deters.size(1);
  auto idx = assignment.reshape({b.B, b.T});
  auto target = learn::shiftTime(idx, cfg_.target_offset).reshape({-1});
  auto same = target == assignment;
  auto pick = learn::randomIndex(b.B * b.T, b.B * b.T, device_);
  target = torch::where(same, assignment.index_select(0, pick), target).index_select(0, b.sel);
  auto cond = learn::oneHot(target, N_, torch::kFloat);
  learn::ActorRecord actor;  // the actor's distribution along the rollout, for the actor loss
  auto traj = b.rssm.imagine(
      b.start, [&](const torch::Tensor& f) { return ac_.act(torch::cat({f, cond}, -1), actor); }, H);
  auto goal = landmark_deters.index_select(0, target);           // [n, D]
  auto deters = traj.state.deter.slice(0, 1, H + 1);            // [H, n, D]
  auto reach = -(deters - goal.unsqueeze(0)).norm(2, -1);        // [H, n]
  auto knn = learn::particleReward(deters.reshape({H * n, D}), cfg_.knn, cfg_.knn_block).reshape({H, n});
  auto reward = reach + cfg_.knn_scale * knn;
  auto input = torch::cat({traj.feat, cond.unsqueeze(0).expand({H + 1, n, N_})}, -1);
  auto m = ac_.update(input, reward, torch::Tensor(), &actor);
  m["highway/reach"] = reach.mean().item<double>();
  m["highway/knn"] = knn.mean().item<double>();
  return m;
}

torch::Tensor Highway::act(const torch::Tensor& feat, int landmark, bool sample) {
  auto l = torch::full({1}, landmark, torch::TensorOptions().dtype(torch::kInt64).device(device_));
  return ac_.act(torch::cat({feat, learn::oneHot(l, N_, torch::kFloat)}, -1), sample);
}

}  // namespace drs::agent

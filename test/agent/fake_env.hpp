#pragma once
// FakeEnv: a fast, deterministic Env for tests of loops over any Env (the episode runner, the
// goal server). A point in a 10 x 10 square moves by 0.5 * action per step; the image shows it as
// a bright square on black; two goals; the worlds' pose rule with position_l1 0.5.
#include <algorithm>
#include <cmath>

#include "dr_strategy/core/env.hpp"

namespace drs::test {

class FakeEnv : public core::Env {
 public:
  /// Images of image_size x image_size; goal trials stop after step_limit steps.
  explicit FakeEnv(int image_size = 16, int step_limit = 20) : size_(image_size), limit_(step_limit) {
    goals_.push_back(core::Goal{"near", core::WorldState{core::Pose2{6, 5, 0}, {}}});
    goals_.push_back(core::Goal{"far", core::WorldState{core::Pose2{9, 9, 0}, {}}});
  }

  std::string name() const override { return "fake"; }
  int actionDim() const override { return 2; }
  int imageSize() const override { return size_; }
  int episodeLength() const override { return 1000; }
  double stepSeconds() const override { return 0.1; }
  core::Observation reset(std::uint64_t seed) override {
    resets_++;
    return place(core::Pose2{5, 5, 0});
  }
  /// Near starts: `radius` from the goal at an angle of seed radians, clamped to the square.
  core::Observation resetNear(const core::Goal& g, double radius, std::uint64_t seed) override {
    resets_++;
    const double a = static_cast<double>(seed);
    return place(core::Pose2{std::clamp(g.state.pose.x + radius * std::cos(a), 0.0, 10.0),
                       std::clamp(g.state.pose.y + radius * std::sin(a), 0.0, 10.0), a});
  }
  core::Observation step(const std::vector<float>& a) override {
    core::checkAction(a, 2);
    ++steps_;
    state_.pose.x = std::clamp(state_.pose.x + 0.5 * a[0], 0.0, 10.0);
    state_.pose.y = std::clamp(state_.pose.y + 0.5 * a[1], 0.0, 10.0);
    return observe(false);
  }
  core::WorldState state() const override { return state_; }
  core::Image renderState(const core::WorldState& s) override {
    core::Image img(size_, size_);
    const int cx = static_cast<int>(s.pose.x / 10.0 * (size_ - 1)), cy = static_cast<int>(s.pose.y / 10.0 * (size_ - 1));
    for (int y = std::max(0, cy - 1); y <= std::min(size_ - 1, cy + 1); ++y)
      for (int x = std::max(0, cx - 1); x <= std::min(size_ - 1, cx + 1); ++x) img.at(x, y)[0] = img.at(x, y)[1] = 255;
    return img;
  }
  const std::vector<core::Goal>& goals() const override { return goals_; }
  bool success(const core::Goal& g, const core::WorldState& s) const override { return core::poseSuccess(g.state.pose, s.pose, 0.5, 0); }
  int goalStepLimit() const override { return limit_; }
  int goalTrials() const override { return 2; }

  /// Puts the point at `p` (a trial's start anywhere); returns that observation.
  core::Observation place(const core::Pose2& p) {
    state_.pose = p;
    return observe(true);
  }
  /// The current observation, without stepping.
  core::Observation observe(bool is_first = false) {
    core::Observation o;
    o.image = renderState(state_);
    o.state = state_;
    o.is_first = is_first;
    o.step = steps_;
    return o;
  }
  /// Steps taken since construction.
  int steps() const { return steps_; }
  /// Resets since construction.
  int resets() const { return resets_; }

 private:
  int size_, limit_, steps_ = 0, resets_ = 0;
  core::WorldState state_{core::Pose2{5, 5, 0}, {}};
  std::vector<core::Goal> goals_;
};

}  // namespace drs::test

#include "dr_strategy/core/env.hpp"

#include <cmath>

#include "dr_strategy/core/error.hpp"

namespace drs::core {

void checkAction(const std::vector<float>& action, int dim) {
  if (static_cast<int>(action.size()) != dim)
    throw InvalidInput("action has " + std::to_string(action.size()) + " values, expected " +
                       std::to_string(dim));
  for (size_t i = 0; i < action.size(); ++i) {
    if (!std::isfinite(action[i]))
      throw InvalidInput("action[" + std::to_string(i) + "] is not finite");
    if (action[i] < -1.0f || action[i] > 1.0f)
      throw InvalidInput("action[" + std::to_string(i) + "] = " + std::to_string(action[i]) +
                         " is outside [-1, 1]");
  }
}

Observation Env::resetNear(const Goal& goal, double radius, std::uint64_t) {
  throw InvalidInput(name() + " cannot start near a goal (goal " + goal.name + ", radius " + std::to_string(radius) +
                     "): it has no poses to place the agent at");
}

double wrapAngle(double a) {
  a = std::fmod(a + M_PI, 2 * M_PI);
  if (a <= 0) a += 2 * M_PI;
  return a - M_PI;
}

bool poseSuccess(const Pose2& g, const Pose2& p, double position_l1, double heading_deg) {
  if (std::abs(p.x - g.x) + std::abs(p.y - g.y) >= position_l1) return false;
  if (heading_deg > 0 && std::abs(wrapAngle(p.yaw - g.yaw)) >= heading_deg * M_PI / 180.0) return false;
  return true;
}

}  // namespace drs::core

#include "dr_strategy/agent/landmark_poses.hpp"

#include <algorithm>

#include <yaml-cpp/yaml.h>

#include "dr_strategy/core/atomic_file.hpp"
#include "dr_strategy/core/yaml_util.hpp"

namespace drs::agent {

void LandmarkPoses::reset(int n) {
  sx_.assign(std::max(0, n), 0.0);
  sy_.assign(std::max(0, n), 0.0);
  count_.assign(std::max(0, n), 0);
}

void LandmarkPoses::add(int landmark, const core::Pose2& p) {
  if (landmark < 0 || landmark >= size()) return;
  sx_[landmark] += p.x;
  sy_[landmark] += p.y;
  ++count_[landmark];
}

std::uint64_t LandmarkPoses::total() const {
  std::uint64_t t = 0;
  for (auto c : count_) t += c;
  return t;
}

int LandmarkPoses::inUse() const {
  return static_cast<int>(std::count_if(count_.begin(), count_.end(), [](auto c) { return c > 0; }));
}

core::Pose2 LandmarkPoses::mean(int l) const {
  const double n = static_cast<double>(std::max<std::uint64_t>(1, count_[l]));
  return core::Pose2{sx_[l] / n, sy_[l] / n, 0.0};
}

void LandmarkPoses::save(const std::string& path) const {
  YAML::Emitter e;
  std::vector<double> c(count_.begin(), count_.end());
  e << YAML::BeginMap << YAML::Key << "sum_x" << YAML::Value << YAML::Flow << sx_ << YAML::Key << "sum_y"
    << YAML::Value << YAML::Flow << sy_ << YAML::Key << "count" << YAML::Value << YAML::Flow << c << YAML::EndMap;
  core::atomicWriteText(path, std::string(e.c_str()) + "\n");
}

LandmarkPoses LandmarkPoses::load(const std::string& path) {
  core::YamlField f = core::YamlField::loadFile(path);
  const auto x = f["sum_x"].as<std::vector<double>>(), y = f["sum_y"].as<std::vector<double>>();
  const auto c = f["count"].as<std::vector<double>>();
  if (y.size() != x.size()) f["sum_y"].fail("expected " + std::to_string(x.size()) + " values (as sum_x)");
  if (c.size() != x.size()) f["count"].fail("expected " + std::to_string(x.size()) + " values (as sum_x)");
  LandmarkPoses p(static_cast<int>(x.size()));
  p.sx_ = x;
  p.sy_ = y;
  for (size_t i = 0; i < c.size(); ++i) {
    if (!(c[i] >= 0)) f["count"].fail("expected counts >= 0");
    p.count_[i] = static_cast<std::uint64_t>(c[i]);
  }
  return p;
}

}  // namespace drs::agent

#pragma once
// Where the landmarks lie in the world, for displays (rviz, maps): the mean ground-truth pose of
// the states the agent was in while a landmark was its nearest. Never fed to a model.
#include <cstdint>
#include <string>
#include <vector>

#include "dr_strategy/core/types.hpp"

namespace drs::agent {

/// Per landmark: the sum of the poses assigned to it and their count.
class LandmarkPoses {
 public:
  /// `n` landmarks, none placed.
  explicit LandmarkPoses(int n = 0) { reset(n); }
  /// Forgets every pose; `n` landmarks.
  void reset(int n);
  /// Adds a pose to `landmark` (ignored if out of range, e.g. -1 before the first act()).
  void add(int landmark, const core::Pose2& pose);
  /// Number of landmarks.
  int size() const { return static_cast<int>(count_.size()); }
  /// Poses assigned to landmark `l`.
  std::uint64_t count(int l) const { return count_[l]; }
  /// Poses assigned to every landmark.
  std::uint64_t total() const;
  /// Landmarks with at least one pose.
  int inUse() const;
  /// Mean position of landmark `l` (yaw 0); only meaningful if count(l) > 0.
  core::Pose2 mean(int l) const;
  /// Writes the sums as YAML, atomically.
  void save(const std::string& path) const;
  /// Reads a file written by save(); throws ConfigError naming the file and field if malformed.
  static LandmarkPoses load(const std::string& path);

 private:
  std::vector<double> sx_, sy_;
  std::vector<std::uint64_t> count_;
};

}  // namespace drs::agent

#pragma once
// Plain data types shared by the simulator, the agent and the nodes. No torch, no ROS.
#include <cstdint>
#include <string>
#include <vector>

namespace drs::core {

/// An 8-bit RGB image, row-major, top row first, 3 bytes per pixel (ROS encoding rgb8).
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> data;  ///< width * height * 3 bytes

  Image() = default;
  /// A black image of the given size.
  Image(int w, int h) : width(w), height(h), data(static_cast<size_t>(w) * h * 3, 0) {}
  /// Pointer to the 3 bytes of pixel (x, y), y = 0 the top row.
  std::uint8_t* at(int x, int y) { return data.data() + (static_cast<size_t>(y) * width + x) * 3; }
  /// Const pointer to the 3 bytes of pixel (x, y).
  const std::uint8_t* at(int x, int y) const {
    return data.data() + (static_cast<size_t>(y) * width + x) * 3;
  }
  /// True if the image has no pixels.
  bool empty() const { return width <= 0 || height <= 0; }
};

/// Planar pose in the world (map) frame: metres (world units) and radians, yaw about +z.
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

/// Ground-truth state of a world: the agent's pose plus world-specific joint values
/// (empty for rooms and mazes; kitchen object joints for the kitchen).
struct WorldState {
  Pose2 pose;
  std::vector<double> joints;
};

/// One step's output of an Env.
struct Observation {
  Image image;             ///< the camera image the agent sees
  WorldState state;        ///< ground truth, for evaluation and visualisation only
  bool is_first = false;   ///< first observation of an episode (after reset or an episode boundary)
  bool is_last = false;    ///< last observation of an episode (the world keeps going after it)
  std::uint64_t step = 0;  ///< steps since reset
};

/// Which of the agent's policies chooses the actions (the agent's strategy switches between them).
enum class Phase { Explorer, Highway, Achiever };
/// Name of a phase ("explorer", "highway", "achiever").
inline const char* phaseName(Phase p) {
  switch (p) {
    case Phase::Explorer: return "explorer";
    case Phase::Highway: return "highway";
    case Phase::Achiever: return "achiever";
  }
  return "?";
}

/// A goal of a world's evaluation set.
struct Goal {
  std::string name;  ///< e.g. "room3_a"
  WorldState state;  ///< the state the agent must reach (pose; joints for the kitchen)
};

}  // namespace drs::core

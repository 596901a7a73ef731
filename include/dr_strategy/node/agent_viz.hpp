#pragma once
// The dr_strategy node's rviz and diagnostics messages as static converters from plain data
// (grid_map's GridMapRosConverter is the model): the node keeps the data and the publishers.
#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <ros/ros.h>
#include <nav_msgs/Path.h>
#include <sensor_msgs/Image.h>
#include <std_msgs/ColorRGBA.h>
#include <std_msgs/Header.h>
#include <visualization_msgs/MarkerArray.h>

#include "dr_strategy/core/types.hpp"

namespace drs::node {

/// Where the agent has been: the poses assigned to each landmark (the markers sit at their mean)
/// and the last poses of the trajectory.
struct LandmarkTracks {
  std::vector<double> sx, sy;        ///< per landmark: sums of the assigned poses' x and y
  std::vector<std::uint64_t> count;  ///< per landmark: poses assigned
  std::deque<core::Pose2> path;            ///< the trajectory, oldest first
  size_t path_length = 3000;         ///< poses kept in `path`

  /// Forgets every landmark's poses; `landmarks` landmarks from now on.
  void reset(int landmarks);
  /// Adds `p` to the trajectory and, if `landmark` is one, to its poses.
  void track(int landmark, const core::Pose2& p);
  /// Landmarks holding at least one pose.
  int inUse() const;
};

/// What the train-mode diagnostics show.
struct TrainingStatus {
  std::uint64_t frames = 0, updates = 0, arrivals = 0, picks = 0;  ///< highway arrivals of picks
  double frames_per_s = 0;
  std::string phase;                      ///< the acting phase, or the seed frames
  int landmarks_visited = 0;              ///< landmarks holding tracked poses
  std::map<std::string, double> metrics;  ///< the last update's
};

/// Converters of the node's data to messages; stateless.
class AgentViz {
 public:
  /// The trajectory as a nav_msgs/Path (poses at z = 0.05).
  static nav_msgs::Path path(const LandmarkTracks& t, const std_msgs::Header& h);
  /// Landmarks holding poses: a sphere at their mean pose (size by share of poses) coloured by
  /// curiosity relative to the most curious, a label, and a white ring on `target` (-1: none).
  /// Starts with a DELETEALL so that markers of vanished landmarks go.
  static visualization_msgs::MarkerArray landmarks(const LandmarkTracks& t, const std::vector<double>& curiosity,
                                                   int target, const std_msgs::Header& h);
  /// The current goal: a green column at the mean pose of the goal's landmark (nothing if
  /// !active or the landmark holds no poses), after a DELETEALL.
  static visualization_msgs::MarkerArray goal(const LandmarkTracks& t, int landmark, bool active,
                                              const std_msgs::Header& h);
  /// Decoded landmark images, upscaled to about 64 px and tiled 8 wide.
  static sensor_msgs::Image landmarkImages(std::vector<core::Image> images, const std_msgs::Header& h);
  /// The goal image as the model sees it, upscaled to about 128 px.
  static sensor_msgs::Image goalImage(const core::Image& image, const std_msgs::Header& h);
  /// One OK status named "<node>: <name>" with `message` and the key-value pairs.
  static diagnostic_msgs::DiagnosticArray diagnostics(const std::string& node, const std::string& name,
                                                      const std::string& message,
                                                      const std::vector<std::pair<std::string, std::string>>& kv,
                                                      const ros::Time& stamp);
  /// The key-value pairs of the train-mode diagnostics (losses and returns of the last update).
  static std::vector<std::pair<std::string, std::string>> trainingValues(const TrainingStatus& s);
  /// Heat colour of v in [0, 1]: blue, green, red.
  static std_msgs::ColorRGBA heat(double v, double alpha = 0.9);
};

/// The dr_strategy node's marker, image and diagnostics publishers with the tracks they show.
class AgentVizPublishers {
 public:
  /// Advertises ~landmarks, ~trajectory, ~goal, ~landmark_images, ~goal_image (latched) and
  /// /diagnostics; markers in `frame`, `path_length` poses kept.
  AgentVizPublishers(ros::NodeHandle& pnh, const std::string& frame, int path_length);
  /// The poses shown.
  LandmarkTracks tracks;
  /// Publishes the trajectory.
  void publishPath();
  /// Publishes the landmark markers with `target` ringed (-1: none).
  void publishLandmarks(const std::vector<double>& curiosity, int target);
  /// Publishes the goal marker (cleared if !active).
  void publishGoal(int landmark, bool active);
  /// Publishes the decoded landmark images (nothing if empty).
  void publishLandmarkImages(std::vector<core::Image> images);
  /// Publishes the goal image.
  void publishGoalImage(const core::Image& image);
  /// Publishes one diagnostics status `name`.
  void publishDiagnostics(const std::string& name, const std::string& message,
                          const std::vector<std::pair<std::string, std::string>>& kv);

  /// A header stamped now, in the markers' frame unless !with_frame.
  std_msgs::Header header(bool with_frame = true) const;

 private:
  ros::Publisher landmarks_, path_, goal_, lm_images_, goal_image_, diagnostics_;
  std::string frame_, node_name_;
};

}  // namespace drs::node

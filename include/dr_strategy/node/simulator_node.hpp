#pragma once
// SimulatorNode: serves an Env (a world of worlds/) on ROS, lock-step through ~step.
#include <memory>
#include <string>

#include <image_transport/image_transport.h>
#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include "dr_strategy/EvalGoals.h"
#include "dr_strategy/Observe.h"
#include "dr_strategy/RenderGoal.h"
#include "dr_strategy/Reset.h"
#include "dr_strategy/Step.h"
#include "dr_strategy/core/env.hpp"

namespace drs::node {

/// The node's parameters as a plain struct (read from ~ params by fromParams).
struct SimulatorParams {
  std::string world = "four_rooms";  ///< ~world: name in worlds/ or a path
  int image_size = 64;               ///< ~image_size
  int seed = 0;                      ///< ~seed: used by the first reset
  bool publish_clock = true;         ///< ~publish_clock: publish /clock (sim time) after each step
  std::string map_frame = "map", odom_frame = "odom", base_frame = "base_link",
              camera_frame = "camera_optical";  ///< ~*_frame
  /// Reads the private parameters; throws ConfigError on a bad value.
  static SimulatorParams fromParams(const ros::NodeHandle& pnh);
};

/// Publishes camera/image_raw, camera/camera_info, odom, tf, latched world_markers and /clock;
/// serves ~step, ~reset, ~observe, ~render_goal and ~eval_goals, and sets the private params
/// ~action_dim, ~episode_length, ~step_seconds and ~world_name for clients (RosEnv). Every callback catches and answers
/// success=false with the reason; a refused request changes nothing.
/// For the kitchen it also sets robot_description (the arm's URDF) and kitchen_description (the
/// scene's), publishes joint_states (arm and object joints) and the tf of every arm and scene
/// link (map -> world -> links; fixed ones on /tf_static), so rviz's RobotModel shows both
/// without a robot_state_publisher; the camera frame hangs from map (a fixed camera).
class SimulatorNode {
 public:
  /// Loads the world (throws ConfigError on a bad world) and publishes the first observation.
  SimulatorNode(ros::NodeHandle nh, ros::NodeHandle pnh, const SimulatorParams& params);
  ~SimulatorNode();
  /// The env being served.
  core::Env& env() { return *env_; }

 private:
  bool onStep(dr_strategy::Step::Request& req, dr_strategy::Step::Response& res);
  bool onReset(dr_strategy::Reset::Request& req, dr_strategy::Reset::Response& res);
  bool onObserve(dr_strategy::Observe::Request& req, dr_strategy::Observe::Response& res);
  bool onRenderGoal(dr_strategy::RenderGoal::Request& req, dr_strategy::RenderGoal::Response& res);
  bool onEvalGoals(dr_strategy::EvalGoals::Request& req, dr_strategy::EvalGoals::Response& res);
  /// Publishes image, camera_info, odom, tf and /clock for `obs` and returns its message.
  dr_strategy::Observation publish(const core::Observation& obs);
  void publishMarkers();
  /// Kitchen: joint_states and the links' tf for `obs`.
  void publishKitchen(const core::Observation& obs, const ros::Time& stamp);

  SimulatorParams params_;
  ros::NodeHandle nh_, pnh_;
  std::unique_ptr<core::Env> env_;
  image_transport::ImageTransport it_;
  image_transport::CameraPublisher camera_pub_;  ///< camera/image_raw + camera/camera_info
  ros::Publisher odom_pub_, markers_pub_, clock_pub_;
  ros::ServiceServer step_srv_, reset_srv_, observe_srv_, render_srv_, goals_srv_;
  dr_strategy::Observation last_obs_;  ///< the last observation published (for ~observe)
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  ros::Publisher joint_pub_;  ///< kitchen only
  std::uint64_t ticks_ = 0;  ///< steps since start (sim time = 1 s + ticks * step seconds)
  core::Pose2 last_pose_;
  bool camera_looks_down_ = false;
};

}  // namespace drs::node

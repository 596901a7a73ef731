#pragma once
// AgentNode: the dr_strategy node. Serve mode answers reach_goal_image (service and action) by
// driving the simulator through RosEnv; train mode runs the learner's loop (trainOnEnv) over
// RosEnv and publishes the experience. Both publish diagnostics and rviz markers.
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <actionlib/server/simple_action_server.h>
#include <ros/ros.h>
#include <std_msgs/String.h>

#include "dr_strategy/ReachGoalImage.h"
#include "dr_strategy/ReachGoalImageAction.h"
#include "dr_strategy/agent/agent.hpp"
#include "dr_strategy/agent/goal_server.hpp"
#include "dr_strategy/agent/train_loop.hpp"
#include "dr_strategy/node/agent_viz.hpp"
#include "dr_strategy/node/ros_env.hpp"

namespace drs::node {

/// The node's parameters as a plain struct (read from ~ params by fromParams).
struct AgentNodeParams {
  std::string mode = "serve";          ///< ~mode: serve | train
  std::string run;                     ///< ~run: run directory (serve: loaded; train: written/resumed)
  std::string preset = "cpu";          ///< ~preset (train): preset name or file
  std::string kind = "drstrategy";     ///< ~agent (train): agent or baseline
  std::string world;                   ///< ~world (train): run name in state.yaml ("" = simulator's)
  std::uint64_t frames = 100000;       ///< ~frames (train): total env frames of the run
  std::uint64_t seed = 0;              ///< ~seed
  int threads = 0;                     ///< ~threads: torch threads (0 = the preset's)
  std::vector<std::string> overrides;  ///< ~set: "a.b=value" preset overrides (train); agent.* only (serve)
  std::string simulator = "simulator"; ///< ~simulator: namespace of the simulator's services
  int max_steps = 0;                   ///< ~max_steps: default goal step limit (0 = the world's)
  double reach_distance = 0.1;         ///< ~reach_distance: "reached" below this predicted distance
  bool reload = true;                  ///< ~reload: reload checkpoints announced on `checkpoint`
  bool learn = true;                   ///< ~learn (train): false = an actor of a fleet: acts and
                                       ///< publishes experience, learns nothing, and loads the
                                       ///< checkpoints a trainer announces on `checkpoint` between episodes
  bool exit_when_done = true;          ///< ~exit_when_done (train): exit when the frames are done
  std::string frame_id = "map";        ///< ~frame_id: frame of markers and the trajectory
  int viz_every = 10;                  ///< ~viz_every: steps between marker/path publications
  int path_length = 3000;              ///< ~path_length: poses kept in the trajectory
  int images_every = 1000;             ///< ~images_every (train): frames between landmark images
  int wait_for_subscribers = 0;        ///< ~wait_for_subscribers (train): wait up to 30 s for this
                                       ///< many `experience` subscribers (a recorder) before starting
  std::vector<std::string> shutdown_when_done;  ///< ~shutdown_when_done (train): nodes to shut down
                                                ///< when training ends (train.launch: the others)
  /// Reads the private parameters; throws ConfigError on a bad value.
  static AgentNodeParams fromParams(const ros::NodeHandle& pnh);
};

/// The dr_strategy node. Contract:
/// - serve: one goal at a time, by agent::GoalServer's rules (tested there without a roscore). A
///   service request while a goal runs is refused (success=false); a new action goal preempts the
///   running action goal; a service request during an action goal and an action goal during a
///   service request are refused. Bad goal images are refused with the reason and the node keeps
///   serving. Each goal is an agent::reachGoal from the simulator's current state.
/// - train: reach_goal_image refuses (success=false, "train mode"); the loop stops on shutdown
///   with a checkpoint. With ~learn false (an actor) the newest checkpoint announced on
///   `checkpoint` is loaded at the next episode start (and at the first observation), never
///   during an episode; a checkpoint that does not load is logged and the current model kept.
class AgentNode {
 public:
  /// Connects to the simulator and loads the run (serve) or checks the config (train); throws
  /// ConfigError / DataError with the reason.
  AgentNode(ros::NodeHandle nh, ros::NodeHandle pnh, const AgentNodeParams& params);
  ~AgentNode();
  /// Serve: returns at shutdown. Train: runs the loop; returns its exit code (then spins until
  /// shutdown unless ~exit_when_done).
  int run();

 private:
  /// The request's limits: 0 takes the node's ~max_steps / ~reach_distance.
  agent::GoalLimits limits(int max_steps, double reach_distance, bool achiever_only) const;
  /// Serves one goal request through the GoalServer, with markers, feedback after every step
  /// and diagnostics; throws InvalidInput for a bad goal image.
  agent::ServeResult serveGoal(agent::GoalCaller caller, const sensor_msgs::Image& goal,
                               const agent::GoalLimits& limits, const std::function<bool()>& stop,
                               const std::function<void(const agent::ActInfo&, int, const core::Pose2&)>& feedback);
  bool onService(dr_strategy::ReachGoalImage::Request& req, dr_strategy::ReachGoalImage::Response& res);
  void onAction(const dr_strategy::ReachGoalImageGoalConstPtr& goal);
  void onCheckpoint(const std_msgs::StringConstPtr& msg);
  /// Serve: publishes the landmarks (placed by the run's landmark_poses.yaml, coloured by the
  /// loaded model's curiosity) and their images.
  void showRun();
  /// Loads a checkpoint into the serving agent (the GoalServer's loader: no goal runs); logs and
  /// keeps the old one on error.
  void loadCheckpoint(const std::string& path);
  /// Converts and checks a goal request; throws InvalidInput with the reason.
  core::Image goalImage(const sensor_msgs::Image& msg) const;
  /// Train mode's options from the params (the world: ~world, else the simulator's once connected).
  agent::TrainOptions trainOptions() const;
  int trainLoop();

  AgentNodeParams params_;
  ros::NodeHandle nh_, pnh_;
  std::unique_ptr<RosEnv> env_;
  std::unique_ptr<agent::Agent> agent_;  ///< serve mode
  std::unique_ptr<agent::GoalServer> server_;  ///< serve mode: one goal at a time
  std::unique_ptr<AgentVizPublishers> viz_;
  std::mutex viz_mutex_;                  ///< markers are published from the goal's and the callbacks' threads
  std::vector<double> serve_curiosity_;   ///< serve: the loaded model's landmark curiosity
  ros::ServiceServer service_;
  std::unique_ptr<actionlib::SimpleActionServer<dr_strategy::ReachGoalImageAction>> action_;
  ros::Subscriber checkpoint_sub_;
  ros::Publisher experience_pub_, checkpoint_pub_, loaded_pub_;
  std::mutex pending_mutex_;
  std::string pending_checkpoint_;  ///< train mode, ~learn false: announced, not loaded yet
  std::uint64_t goals_served_ = 0, goals_reached_ = 0;  ///< under viz_mutex_
};


}  // namespace drs::node

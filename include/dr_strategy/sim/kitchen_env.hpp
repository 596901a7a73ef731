#pragma once
// RoboKitchen (reference.md): a 7-DoF arm read from a URDF, simulated in ODE among the kitchen
// objects of a scene URDF, controlled in end-effector space through damped-least-squares IK and
// seen from a fixed third-person camera.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "dr_strategy/sim/envs.hpp"
#include "dr_strategy/sim/kitchen_model.hpp"

namespace drs::sim {

class UrdfPhysics;
class PrimitiveRenderer;

/// The kitchen world.
///
/// Action (7 values in [-1, 1]): tcp translation x, y, z (world frame, position_step metres per
/// env step at 1), rotation about world x, y, z (rotation_step radians per env step at 1) and
/// the gripper (-1 fully open, +1 closed). One agent step = action_repeat env steps of
/// frame_skip physics steps each; every env step moves a commanded tcp pose (kept within a few
/// centimetres of the measured one), solves DLS IK towards it from the measured joints and
/// servos the joint motors to the solution.
///
/// State (WorldState::joints): the object values in kitchen.objects order (1 value per
/// revolute/prismatic object; x, y, z, qw, qx, qy, qz for a free one), then the arm chain joints
/// base to tip, then the finger joints. WorldState::pose is the tcp's (x, y, yaw).
///
/// Episodes: with kitchen.reset_each_episode (the default, as LEXA) the step after an is_last
/// observation ignores its action and returns the start state with is_first = true.
class KitchenEnv : public WorldEnv {
 public:
  /// Loads both URDFs and validates the spec against them; throws ConfigError naming the file,
  /// field and value (missing links or joints, wrong joint types, goal values outside limits).
  KitchenEnv(WorldSpec spec, int image_size);
  ~KitchenEnv() override;

  int actionDim() const override { return 7; }
  double stepSeconds() const override;
  core::Image renderState(const core::WorldState& state) override;
  /// Throws InvalidInput unless `state` has one finite value per jointNames() entry.
  void checkState(const core::WorldState& state) const override;
  /// All objects match the goal (reference.md): thresholds on the same side, tolerances, kettle xy.
  bool success(const core::Goal& goal, const core::WorldState& state) const override;
  core::Observation step(const std::vector<float>& action) override;

  /// The arm's URDF model (its xml() is the robot_description).
  const UrdfModel& armModel() const { return arm_; }
  /// The kitchen scene's URDF model.
  const UrdfModel& sceneModel() const { return scene_; }
  /// Kinematics of the controlled chain (base link frame).
  const ArmKinematics& kinematics() const { return *kin_; }
  /// The arm base pose in the world.
  const Eigen::Isometry3d& armBase() const { return arm_base_; }
  /// The tcp pose in the world for a state.
  Eigen::Isometry3d tcpPose(const core::WorldState& s) const;
  /// Name of every entry of WorldState::joints (free objects: "<name>.x" ... "<name>.qz").
  const std::vector<std::string>& jointNames() const { return joint_names_; }
  /// Index in WorldState::joints of the first value of object `name`; throws InvalidInput if unknown.
  int objectOffset(const std::string& name) const;
  /// Index in WorldState::joints of the first arm chain joint.
  int armOffset() const { return arm_offset_; }
  /// Per-link world poses of the arm for a state (link names from armModel()).
  std::vector<Eigen::Isometry3d> armLinkPoses(const core::WorldState& s) const;
  /// Per-link world poses of the kitchen scene for a state (link names from sceneModel()).
  std::vector<Eigen::Isometry3d> sceneLinkPoses(const core::WorldState& s) const;
  /// True if object `i` (kitchen.objects index) is "on" in `s` (threshold objects only).
  bool objectOn(int i, const core::WorldState& s) const;

 protected:
  void advance(const std::vector<float>& action) override;
  void placeAtStart() override;

 private:
  core::WorldState readState() const;
  UrdfModel::Values armValues(const core::WorldState& s) const;
  UrdfModel::Values sceneValues(const core::WorldState& s) const;
  void setPhysics(const core::WorldState& s);

  UrdfModel arm_, scene_;
  std::unique_ptr<ArmKinematics> kin_;
  Eigen::Isometry3d arm_base_ = Eigen::Isometry3d::Identity();
  Eigen::VectorXd home_;
  std::vector<int> object_joint_, object_offset_;  // per object: scene joint, offset in the state
  std::vector<int> finger_joint_;                   // arm joint index per finger
  int arm_offset_ = 0, state_size_ = 0;
  std::vector<std::string> joint_names_;
  core::WorldState start_;
  std::unique_ptr<UrdfPhysics> physics_;
  int arm_id_ = 0, scene_id_ = 0;
  std::unique_ptr<PrimitiveRenderer> view_;
  int static_part_ = -1;
  std::vector<int> arm_parts_, scene_parts_;         // per link, -1 if nothing to draw
  std::vector<int> indicator_link_, indicator_on_;  // per object: scene link, part drawn when on
  // The commanded tcp pose: actions move it; it is kept within a lead of the measured tcp so that
  // a blocked arm does not wind up. Reset with the physics.
  Eigen::Isometry3d command_ = Eigen::Isometry3d::Identity();
};

}  // namespace drs::sim

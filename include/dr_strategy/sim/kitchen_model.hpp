#pragma once
// Articulated models read from URDF (urdfdom): the arm and the kitchen scene. The URDF, not code,
// defines links, shapes, joints, limits and dynamics; this header holds the parsed, validated
// model, its forward kinematics and a damped-least-squares IK for a serial chain of it.
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "dr_strategy/sim/world_spec.hpp"

namespace drs::sim {

/// Primitive shapes (meshes are refused).
enum class ShapeType { Box, Cylinder, Sphere };

/// One visual or collision primitive, in its link's frame.
struct Shape {
  ShapeType type = ShapeType::Box;
  Eigen::Vector3d size{0, 0, 0};  ///< box: full extents; cylinder: (radius, length, 0) along z; sphere: (radius, 0, 0)
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< shape frame in the link frame
  Color color{0.7f, 0.7f, 0.7f};
};

/// Kinds of joint we simulate (URDF "continuous" is a revolute joint without limits).
enum class JointType { Fixed, Revolute, Prismatic, Floating };

/// A URDF link: shapes and (optional) inertia.
struct ModelLink {
  std::string name;
  int parent_joint = -1;  ///< index into UrdfModel::joints(), -1 for the root
  std::vector<Shape> visuals, collisions;
  double mass = 0.0;                                   ///< 0 = no <inertial>
  Eigen::Vector3d com{0, 0, 0};                         ///< centre of mass in the link frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();   ///< about the com, link axes
};

/// A URDF joint between two links.
struct ModelJoint {
  std::string name;
  JointType type = JointType::Fixed;
  int parent_link = -1, child_link = -1;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< child frame in the parent frame at q = 0
  Eigen::Vector3d axis{0, 0, 1};  ///< unit axis in the child frame
  bool limited = false;           ///< lower/upper are meaningful
  double lower = 0.0, upper = 0.0;
  double effort = 0.0, velocity = 0.0;   ///< URDF <limit> effort (N or N m) and velocity
  double damping = 0.0, friction = 0.0;  ///< URDF <dynamics>
};

/// A parsed URDF: links in parent-before-child order, joints, lookup by name.
class UrdfModel {
 public:
  /// Reads and validates `path`; throws ConfigError naming the file and the problem (parse
  /// errors reported by urdfdom are included, as are meshes and other unsupported elements).
  static UrdfModel load(const std::string& path);
  /// Parses URDF XML text; `name` stands in for the file name in errors.
  static UrdfModel parse(const std::string& xml, const std::string& name);

  const std::string& name() const { return name_; }     ///< <robot name>
  const std::string& file() const { return file_; }     ///< where it came from
  const std::string& xml() const { return xml_; }       ///< the text (for robot_description)
  const std::vector<ModelLink>& links() const { return links_; }    ///< root first, parents before children
  const std::vector<ModelJoint>& joints() const { return joints_; }
  /// Index of link `name`, or -1.
  int linkIndex(const std::string& name) const;
  /// Index of joint `name`, or -1.
  int jointIndex(const std::string& name) const;
  /// Index of link `name`; throws ConfigError naming `where` and listing the links if absent.
  int requireLink(const std::string& name, const std::string& where) const;
  /// Index of joint `name`; throws ConfigError naming `where` and listing the joints if absent.
  int requireJoint(const std::string& name, const std::string& where) const;

  /// Joint values for forward kinematics: one scalar per 1-DoF joint, a pose per floating joint.
  struct Values {
    std::vector<double> q;                  ///< by joint index (unused for fixed/floating)
    std::vector<Eigen::Isometry3d> free;    ///< by joint index (used for floating only)
  };
  /// Values with every joint at 0 and every floating joint at its URDF origin.
  Values zeroValues() const;
  /// World pose of every link given the root's pose and the joint values.
  std::vector<Eigen::Isometry3d> linkPoses(const Eigen::Isometry3d& root, const Values& v) const;
  /// Transform of the joint's motion alone (rotation about / translation along the axis by q).
  static Eigen::Isometry3d jointMotion(const ModelJoint& j, double q);

 private:
  std::string name_, file_, xml_;
  std::vector<ModelLink> links_;
  std::vector<ModelJoint> joints_;
  std::map<std::string, int> link_index_, joint_index_;
};

/// Damped-least-squares settings.
struct IkOptions {
  double damping = 0.05;           ///< lambda of J^T (J J^T + lambda^2 I)^-1
  double rotation_weight = 0.3;    ///< metres per radian in the error norm
  int max_iterations = 100;
  double position_tolerance = 1e-3;  ///< metres
  double rotation_tolerance = 1e-2;  ///< radians
  double max_step = 0.2;           ///< largest joint change per iteration (rad or m)
  double nullspace_gain = 0.0;     ///< pull towards `posture` in the null space of the task
};

/// Result of an IK solve.
struct IkResult {
  Eigen::VectorXd q;
  bool converged = false;
  int iterations = 0;
  double position_error = 0.0, rotation_error = 0.0;
};

/// A serial chain of a UrdfModel from a base link to a tip link: every movable joint on the way
/// must be revolute or prismatic. Poses are in the base link's frame unless a base pose is given.
class ArmKinematics {
 public:
  /// Throws ConfigError (naming `where`) if a link is missing, the tip does not descend from the
  /// base, or a joint on the chain is floating.
  ArmKinematics(const UrdfModel& model, const std::string& base_link, const std::string& tip_link,
                const std::string& where);

  int dof() const { return static_cast<int>(joints_.size()); }
  /// Model joint indices of the chain's movable joints, base to tip.
  const std::vector<int>& jointIndices() const { return joints_; }
  /// Lower and upper limits per chain joint (+-inf if unlimited).
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  /// Tip pose for joint values q (size dof()).
  Eigen::Isometry3d fk(const Eigen::VectorXd& q) const;
  /// Geometric 6 x dof Jacobian (linear rows first) at q, in the base frame; also returns the tip pose.
  Eigen::MatrixXd jacobian(const Eigen::VectorXd& q, Eigen::Isometry3d* tip = nullptr) const;
  /// One damped-least-squares step towards `target` from q (limits not applied).
  Eigen::VectorXd dlsStep(const Eigen::VectorXd& q, const Eigen::Isometry3d& target, const IkOptions& o,
                          const Eigen::VectorXd* posture = nullptr) const;
  /// Iterates dlsStep with joint limits until within tolerance or max_iterations.
  IkResult solve(const Eigen::Isometry3d& target, const Eigen::VectorXd& q0, const IkOptions& o,
                 const Eigen::VectorXd* posture = nullptr) const;
  /// Clamps q into the joint limits, `margin` inside them.
  Eigen::VectorXd clampToLimits(const Eigen::VectorXd& q, double margin = 0.0) const;

 private:
  const UrdfModel* model_;
  std::vector<int> joints_;            // movable joints base -> tip
  std::vector<Eigen::Isometry3d> pre_;  // fixed transform before each movable joint (incl. its origin)
  Eigen::Isometry3d post_ = Eigen::Isometry3d::Identity();  // after the last movable joint to the tip
  Eigen::VectorXd lower_, upper_;
};

/// Pose error (position, rotation vector) of `target` relative to `current`, in the world frame.
Eigen::Matrix<double, 6, 1> poseError(const Eigen::Isometry3d& current, const Eigen::Isometry3d& target);

}  // namespace drs::sim

#pragma once
// ODE bodies, geoms, joints, limits and motors built from UrdfModels (internal to the sim layer).
// Links joined by fixed joints become one rigid body; the root group of each model is static
// (fixed to the world at the model's base pose). Revolute joints become hinges, prismatic
// joints sliders, floating joints free bodies.
#include <ode/ode.h>

#include <vector>

#include <Eigen/Geometry>

#include "dr_strategy/sim/kitchen_model.hpp"

namespace drs::sim {

/// Physical parameters of the whole scene.
struct PhysicsOptions {
  double timestep = 0.002;
  int solver_iterations = 40;
  double friction = 1.0;        ///< Coulomb coefficient of contacts
  double free_on_static_friction = 0.3;  ///< free bodies on static furniture (a kettle on a smooth stove)
  double soft_cfm = 1e-4, soft_erp = 0.3;
};

/// One ODE world holding several URDF models. Not copyable.
class UrdfPhysics {
 public:
  /// What a model's geoms collide with.
  enum class Role {
    Robot,  ///< its moving links touch everything but itself; its static links touch only free bodies
    Scene,  ///< its static links and jointed links touch robots and free bodies, not each other
  };

  explicit UrdfPhysics(const PhysicsOptions& options);
  ~UrdfPhysics();
  UrdfPhysics(const UrdfPhysics&) = delete;
  UrdfPhysics& operator=(const UrdfPhysics&) = delete;

  /// Adds `model` (kept by reference: it must outlive this object) with its root at `base`; the
  /// model's moving links have no gravity if `gravity_compensated`. Returns the model's id.
  int addModel(const UrdfModel& model, const Eigen::Isometry3d& base, Role role, bool gravity_compensated);

  /// Places every body of model `m` at the configuration `v`, at rest.
  void setValues(int m, const UrdfModel::Values& v);
  /// Reads the current joint values (and free-body poses) of model `m`.
  UrdfModel::Values values(int m) const;
  /// The current value of 1-DoF joint `j` of model `m` (angles unwrapped beyond +-pi).
  double jointValue(int m, int j) const;
  /// Commands joint `j` of model `m` (revolute or prismatic, not floating) to move at `velocity`
  /// with at most the URDF effort. Joints never commanded hold still with their URDF friction.
  void setJointVelocity(int m, int j, double velocity);
  /// Seeds this world's solver: ODE's quick step reorders constraints with a process-wide random
  /// generator, so each world keeps its own generator state and installs it around its steps.
  void setSeed(unsigned long seed) { rng_ = seed; }
  /// Advances one timestep (contacts, joint damping, motors).
  void step();
  /// True if every body's position and velocity is finite.
  bool finite() const;
  /// Number of dynamic bodies (for tests and diagnostics).
  int bodyCount() const { return static_cast<int>(bodies_.size()); }

 private:
  struct Joint {
    int model = 0, joint = 0;  // indices into models_ / the model's joints
    dJointID id = nullptr;
    JointType type = JointType::Fixed;
    double damping = 0.0;
    bool motor = false;          // commanded by setJointVelocity
    double last_raw = 0.0;       // last ODE hinge angle, for unwrapping
    double unwrapped = 0.0;      // continuous angle
  };
  struct Body {
    dBodyID id = nullptr;
    Eigen::Vector3d com{0, 0, 0};  // com in the group root link frame
  };
  struct Model {
    const UrdfModel* model = nullptr;
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    std::vector<int> group;               // link -> root link of its rigid group
    std::vector<Eigen::Isometry3d> in_group;  // link frame in its group root frame
    std::vector<int> body;                // link (group roots only) -> index in bodies_, -1 static
    std::vector<int> joint;               // model joint -> index in joints_, -1 if fixed/floating
  };
  static void nearCallback(void* data, dGeomID a, dGeomID b);
  void placeBodies(int m, const std::vector<Eigen::Isometry3d>& link_poses);

  PhysicsOptions opt_;
  dWorldID world_ = nullptr;
  dSpaceID space_ = nullptr;
  dJointGroupID contacts_ = nullptr;
  std::vector<Model> models_;
  std::vector<Body> bodies_;
  std::vector<Joint> joints_;
  unsigned long rng_ = 0;
};

}  // namespace drs::sim

#pragma once
// RAII around ODE handles (internal to the sim layer; ODE headers stay out of public headers).
#include <ode/ode.h>

#include <vector>

#include "dr_strategy/sim/world_spec.hpp"

namespace drs::sim {

/// Initialises ODE once per process (thread-safe, idempotent).
void ensureOdeInit();

/// The static walls of a world as ODE box geoms in their own space, plus a probe sphere for
/// overlap queries.
class OdeWalls {
 public:
  /// One box geom per wall; `probe_radius` is the radius of the query sphere.
  OdeWalls(const std::vector<SceneBox>& walls, double probe_radius);
  ~OdeWalls();
  OdeWalls(const OdeWalls&) = delete;
  OdeWalls& operator=(const OdeWalls&) = delete;

  /// True if the probe sphere centred at (x, y, z) touches any wall.
  bool overlaps(double x, double y, double z) const;
  /// The space holding the wall geoms.
  dSpaceID space() const { return space_; }

 private:
  dSpaceID space_ = nullptr;
  dGeomID probe_ = nullptr;
};

/// A sphere body that slides on the floor plane under a horizontal velocity servo, with
/// frictionless contacts against the walls. Heading is kinematic (steering sets it).
class OdeBall {
 public:
  /// A ball of `radius` whose contacts are taken against `walls`.
  OdeBall(const OdeWalls& walls, double radius);
  ~OdeBall();
  OdeBall(const OdeBall&) = delete;
  OdeBall& operator=(const OdeBall&) = delete;

  /// Places the ball at rest at (x, y).
  void place(double x, double y);
  /// Advances `dt` seconds driving the horizontal velocity towards (vx, vy).
  void step(double vx, double vy, double dt);
  /// Current centre (x, y).
  void position(double& x, double& y) const;
  /// Current horizontal velocity.
  void velocity(double& vx, double& vy) const;

 private:
  static void nearCallback(void* data, dGeomID a, dGeomID b);
  const OdeWalls& walls_;
  double radius_;
  dWorldID world_ = nullptr;
  dBodyID body_ = nullptr;
  dGeomID geom_ = nullptr;
  dJointGroupID contacts_ = nullptr;
};

}  // namespace drs::sim

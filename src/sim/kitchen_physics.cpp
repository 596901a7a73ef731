#include "kitchen_physics.hpp"

#include <cmath>

#include "dr_strategy/core/error.hpp"
#include "physics.hpp"

namespace drs::sim {

namespace {

// Collision categories: who touches whom is decided by these bits in ODE's broad phase.
constexpr unsigned long kSceneStatic = 1, kSceneJointed = 2, kRobotMoving = 4, kRobotStatic = 8, kFree = 16;

unsigned long collideBits(unsigned long category) {
  switch (category) {
    case kSceneStatic: return kRobotMoving | kFree;
    case kSceneJointed: return kRobotMoving | kFree;
    case kRobotMoving: return kSceneStatic | kSceneJointed | kFree;
    case kRobotStatic: return kFree;
    default: return kSceneStatic | kSceneJointed | kRobotMoving | kRobotStatic | kFree;
  }
}

void setGeomPose(dGeomID g, const Eigen::Isometry3d& t) {
  dGeomSetPosition(g, t.translation().x(), t.translation().y(), t.translation().z());
  dMatrix3 R;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R[r * 4 + c] = t.linear()(r, c);
    R[r * 4 + 3] = 0;
  }
  dGeomSetRotation(g, R);
}

void setGeomOffset(dGeomID g, const Eigen::Isometry3d& t) {
  dGeomSetOffsetPosition(g, t.translation().x(), t.translation().y(), t.translation().z());
  dMatrix3 R;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R[r * 4 + c] = t.linear()(r, c);
    R[r * 4 + 3] = 0;
  }
  dGeomSetOffsetRotation(g, R);
}

dGeomID makeGeom(dSpaceID space, const Shape& s) {
  switch (s.type) {
    case ShapeType::Box: return dCreateBox(space, s.size.x(), s.size.y(), s.size.z());
    case ShapeType::Cylinder: return dCreateCylinder(space, s.size.x(), s.size.y());
    case ShapeType::Sphere: return dCreateSphere(space, s.size.x());
  }
  return nullptr;
}

Eigen::Isometry3d bodyPose(dBodyID b) {
  const dReal* p = dBodyGetPosition(b);
  const dReal* q = dBodyGetQuaternion(b);  // w, x, y, z
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return t;
}

}  // namespace

UrdfPhysics::UrdfPhysics(const PhysicsOptions& options) : opt_(options) {
  ensureOdeInit();
  world_ = dWorldCreate();
  dWorldSetGravity(world_, 0, 0, -9.81);
  dWorldSetERP(world_, 0.2);
  dWorldSetCFM(world_, 1e-7);
  dWorldSetQuickStepNumIterations(world_, opt_.solver_iterations);
  dWorldSetContactSurfaceLayer(world_, 0.0005);
  dWorldSetContactMaxCorrectingVel(world_, 0.5);
  dWorldSetAutoDisableLinearThreshold(world_, 0.002);
  dWorldSetAutoDisableAngularThreshold(world_, 0.01);
  dWorldSetAutoDisableSteps(world_, 20);
  space_ = dHashSpaceCreate(nullptr);
  contacts_ = dJointGroupCreate(0);
}

UrdfPhysics::~UrdfPhysics() {
  if (contacts_) dJointGroupDestroy(contacts_);
  if (space_) dSpaceDestroy(space_);  // and its geoms
  if (world_) dWorldDestroy(world_);  // and its bodies and joints
}

int UrdfPhysics::addModel(const UrdfModel& model, const Eigen::Isometry3d& base, Role role,
                          bool gravity_compensated) {
  const int mi = static_cast<int>(models_.size());
  Model md;
  md.model = &model;
  md.base = base;
  const auto& links = model.links();
  const auto& joints = model.joints();
  const size_t n = links.size();
  md.group.assign(n, 0);
  md.in_group.assign(n, Eigen::Isometry3d::Identity());
  md.body.assign(n, -1);
  md.joint.assign(joints.size(), -1);
  for (size_t i = 1; i < n; ++i) {
    const ModelJoint& j = joints[links[i].parent_joint];
    if (j.type == JointType::Fixed) {
      md.group[i] = md.group[j.parent_link];
      md.in_group[i] = md.in_group[j.parent_link] * j.origin;
    } else {
      md.group[i] = static_cast<int>(i);
      if (j.type == JointType::Floating && md.group[j.parent_link] != 0)
        throw core::ConfigError(model.file() + ": joint '" + j.name + "'",
                          "a floating joint must hang from the static root of the model");
    }
  }
  // Zero configuration: ODE measures hinge angles and slider positions from where they are made.
  const std::vector<Eigen::Isometry3d> poses = model.linkPoses(base, model.zeroValues());

  // One body per moving group, mass and inertia combined about the group's centre of mass.
  for (size_t g = 1; g < n; ++g) {
    if (md.group[g] != static_cast<int>(g)) continue;
    double mass = 0;
    Eigen::Vector3d mc = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < n; ++i)
      if (md.group[i] == static_cast<int>(g) && links[i].mass > 0) {
        mass += links[i].mass;
        mc += links[i].mass * (md.in_group[i] * links[i].com);
      }
    if (!(mass > 0)) throw core::ConfigError(model.file() + ": link '" + links[g].name + "'", "a moving link needs mass");
    const Eigen::Vector3d com = mc / mass;
    Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
    for (size_t i = 0; i < n; ++i)
      if (md.group[i] == static_cast<int>(g) && links[i].mass > 0) {
        const Eigen::Matrix3d R = md.in_group[i].linear();
        const Eigen::Vector3d d = md.in_group[i] * links[i].com - com;
        I += R * links[i].inertia * R.transpose() +
             links[i].mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
      }
    Body b;
    b.id = dBodyCreate(world_);
    b.com = com;
    dMass m;
    dMassSetZero(&m);
    dMassSetParameters(&m, mass, 0, 0, 0, I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2));
    dBodySetMass(b.id, &m);
    const bool is_free = joints[links[g].parent_joint].type == JointType::Floating;
    if (role == Role::Robot && gravity_compensated) dBodySetGravityMode(b.id, 0);
    if (role == Role::Scene) dBodySetAutoDisableFlag(b.id, 1);
    if (is_free) {
      dBodySetAngularDamping(b.id, 0.01);
      dBodySetLinearDamping(b.id, 0.01);
    }
    md.body[g] = static_cast<int>(bodies_.size());
    bodies_.push_back(b);
  }

  // Geoms: static ones in the world frame, moving ones offset from their body's com.
  for (size_t i = 0; i < n; ++i) {
    const int g = md.group[i];
    const bool is_static = g == 0;
    const bool is_free = !is_static && joints[links[g].parent_joint].type == JointType::Floating;
    unsigned long cat;
    if (role == Role::Robot) cat = is_static ? kRobotStatic : kRobotMoving;
    else cat = is_static ? kSceneStatic : (is_free ? kFree : kSceneJointed);
    for (const Shape& s : links[i].collisions) {
      dGeomID geom = makeGeom(space_, s);
      dGeomSetCategoryBits(geom, cat);
      dGeomSetCollideBits(geom, collideBits(cat));
      if (is_static) {
        setGeomPose(geom, poses[i] * s.pose);
      } else {
        const Body& b = bodies_[md.body[g]];
        dGeomSetBody(geom, b.id);
        setGeomOffset(geom, Eigen::Translation3d(-b.com) * md.in_group[i] * s.pose);
      }
    }
  }
  models_.push_back(md);
  placeBodies(mi, poses);

  // Joints, made at the zero configuration.
  for (size_t ji = 0; ji < joints.size(); ++ji) {
    const ModelJoint& j = joints[ji];
    if (j.type == JointType::Fixed || j.type == JointType::Floating) continue;
    const dBodyID child = bodies_[md.body[j.child_link]].id;
    const int pb = md.body[md.group[j.parent_link]];
    const dBodyID parent = pb >= 0 ? bodies_[pb].id : nullptr;
    const Eigen::Isometry3d frame = poses[j.parent_link] * j.origin;
    const Eigen::Vector3d axis = frame.linear() * j.axis;
    Joint jt;
    jt.model = mi;
    jt.joint = static_cast<int>(ji);
    jt.type = j.type;
    jt.damping = j.damping;
    if (j.type == JointType::Revolute) {
      jt.id = dJointCreateHinge(world_, nullptr);
      dJointAttach(jt.id, child, parent);
      dJointSetHingeAnchor(jt.id, frame.translation().x(), frame.translation().y(), frame.translation().z());
      dJointSetHingeAxis(jt.id, axis.x(), axis.y(), axis.z());
      if (j.limited && j.lower >= -M_PI && j.upper <= M_PI) {
        dJointSetHingeParam(jt.id, dParamLoStop, j.lower);
        dJointSetHingeParam(jt.id, dParamHiStop, j.upper);
      }
      dJointSetHingeParam(jt.id, dParamVel, 0.0);
      dJointSetHingeParam(jt.id, dParamFMax, j.friction);
    } else {
      jt.id = dJointCreateSlider(world_, nullptr);
      dJointAttach(jt.id, child, parent);
      dJointSetSliderAxis(jt.id, axis.x(), axis.y(), axis.z());
      if (j.limited) {
        dJointSetSliderParam(jt.id, dParamLoStop, j.lower);
        dJointSetSliderParam(jt.id, dParamHiStop, j.upper);
      }
      dJointSetSliderParam(jt.id, dParamVel, 0.0);
      dJointSetSliderParam(jt.id, dParamFMax, j.friction);
    }
    models_[mi].joint[ji] = static_cast<int>(joints_.size());
    joints_.push_back(jt);
  }
  setValues(mi, model.zeroValues());
  return mi;
}

void UrdfPhysics::placeBodies(int m, const std::vector<Eigen::Isometry3d>& poses) {
  const Model& md = models_[m];
  for (size_t g = 0; g < md.body.size(); ++g) {
    if (md.body[g] < 0) continue;
    const Body& b = bodies_[md.body[g]];
    const Eigen::Isometry3d t = poses[g] * Eigen::Translation3d(b.com);
    dBodySetPosition(b.id, t.translation().x(), t.translation().y(), t.translation().z());
    Eigen::Quaterniond q(t.linear());
    const dQuaternion dq = {q.w(), q.x(), q.y(), q.z()};
    dBodySetQuaternion(b.id, dq);
    dBodySetLinearVel(b.id, 0, 0, 0);
    dBodySetAngularVel(b.id, 0, 0, 0);
    dBodySetForce(b.id, 0, 0, 0);
    dBodySetTorque(b.id, 0, 0, 0);
    dBodyEnable(b.id);
  }
}

void UrdfPhysics::setValues(int m, const UrdfModel::Values& v) {
  Model& md = models_[m];
  placeBodies(m, md.model->linkPoses(md.base, v));
  for (size_t ji = 0; ji < md.joint.size(); ++ji) {
    if (md.joint[ji] < 0) continue;
    Joint& jt = joints_[md.joint[ji]];
    if (jt.type == JointType::Revolute) {
      jt.last_raw = dJointGetHingeAngle(jt.id);
      jt.unwrapped = v.q[ji];
    }
    jt.motor = false;
  }
}

UrdfModel::Values UrdfPhysics::values(int m) const {
  const Model& md = models_[m];
  UrdfModel::Values v = md.model->zeroValues();
  const auto& joints = md.model->joints();
  for (size_t ji = 0; ji < joints.size(); ++ji) {
    const ModelJoint& j = joints[ji];
    if (j.type == JointType::Floating) {
      const Body& b = bodies_[md.body[j.child_link]];
      v.free[ji] = md.base.inverse() * bodyPose(b.id) * Eigen::Translation3d(-b.com);
    } else if (md.joint[ji] >= 0) {
      const Joint& jt = joints_[md.joint[ji]];
      v.q[ji] = jt.type == JointType::Revolute ? jt.unwrapped : dJointGetSliderPosition(jt.id);
    }
  }
  return v;
}

double UrdfPhysics::jointValue(int m, int j) const {
  const int k = models_[m].joint[j];
  if (k < 0) throw core::InvalidInput("joint " + std::to_string(j) + " of model " + std::to_string(m) + " is not movable");
  const Joint& jt = joints_[k];
  return jt.type == JointType::Revolute ? jt.unwrapped : dJointGetSliderPosition(jt.id);
}

void UrdfPhysics::setJointVelocity(int m, int j, double velocity) {
  const int k = models_[m].joint[j];
  if (k < 0) throw core::InvalidInput("joint " + std::to_string(j) + " of model " + std::to_string(m) + " is not movable");
  Joint& jt = joints_[k];
  const ModelJoint& mj = models_[m].model->joints()[j];
  if (!jt.motor) {
    jt.motor = true;
    if (jt.type == JointType::Revolute) dJointSetHingeParam(jt.id, dParamFMax, mj.effort);
    else dJointSetSliderParam(jt.id, dParamFMax, mj.effort);
  }
  if (jt.type == JointType::Revolute) dJointSetHingeParam(jt.id, dParamVel, velocity);
  else dJointSetSliderParam(jt.id, dParamVel, velocity);
  dBodyEnable(dJointGetBody(jt.id, 0));
}

void UrdfPhysics::nearCallback(void* data, dGeomID a, dGeomID b) {
  auto* self = static_cast<UrdfPhysics*>(data);
  dBodyID b1 = dGeomGetBody(a), b2 = dGeomGetBody(b);
  const bool e1 = b1 && dBodyIsEnabled(b1), e2 = b2 && dBodyIsEnabled(b2);
  if (!e1 && !e2) return;
  if (b1 && b2 && dAreConnectedExcluding(b1, b2, dJointTypeContact)) return;
  constexpr int kMax = 4;
  dContact contact[kMax];
  const int n = dCollide(a, b, kMax, &contact[0].geom, sizeof(dContact));
  const unsigned long ca = dGeomGetCategoryBits(a), cb = dGeomGetCategoryBits(b);
  const bool free_on_static = (ca == kFree && cb == kSceneStatic) || (cb == kFree && ca == kSceneStatic);
  const double mu = free_on_static ? self->opt_.free_on_static_friction : self->opt_.friction;
  for (int i = 0; i < n; ++i) {
    contact[i].surface.mode = dContactApprox1 | dContactSoftCFM | dContactSoftERP;
    contact[i].surface.mu = mu;
    contact[i].surface.soft_cfm = self->opt_.soft_cfm;
    contact[i].surface.soft_erp = self->opt_.soft_erp;
    dJointID j = dJointCreateContact(self->world_, self->contacts_, &contact[i]);
    dJointAttach(j, b1, b2);
  }
}

void UrdfPhysics::step() {
  for (const Joint& jt : joints_) {
    if (jt.damping <= 0) continue;
    if (jt.type == JointType::Revolute) dJointAddHingeTorque(jt.id, -jt.damping * dJointGetHingeAngleRate(jt.id));
    else dJointAddSliderForce(jt.id, -jt.damping * dJointGetSliderPositionRate(jt.id));
  }
  dSpaceCollide(space_, this, &nearCallback);
  dRandSetSeed(rng_);
  dWorldQuickStep(world_, opt_.timestep);
  rng_ = dRandGetSeed();
  dJointGroupEmpty(contacts_);
  for (Joint& jt : joints_) {
    if (jt.type != JointType::Revolute) continue;
    const double raw = dJointGetHingeAngle(jt.id);
    jt.unwrapped += std::remainder(raw - jt.last_raw, 2 * M_PI);
    jt.last_raw = raw;
  }
}

bool UrdfPhysics::finite() const {
  for (const Body& b : bodies_) {
    const dReal* p = dBodyGetPosition(b.id);
    const dReal* v = dBodyGetLinearVel(b.id);
    const dReal* w = dBodyGetAngularVel(b.id);
    for (int i = 0; i < 3; ++i)
      if (!std::isfinite(p[i]) || !std::isfinite(v[i]) || !std::isfinite(w[i])) return false;
  }
  return true;
}

}  // namespace drs::sim

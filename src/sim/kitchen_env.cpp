#include "dr_strategy/sim/kitchen_env.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>

#include "dr_strategy/core/error.hpp"
#include "dr_strategy/sim/primitive_renderer.hpp"
#include "kitchen_physics.hpp"

namespace drs::sim {

namespace {

const char* kFreeNames[7] = {"x", "y", "z", "qw", "qx", "qy", "qz"};

Eigen::Isometry3d poseFrom7(const double* v) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
  if (!(q.norm() > 1e-9) || !std::isfinite(q.norm())) q = Eigen::Quaterniond::Identity();
  t.linear() = q.normalized().toRotationMatrix();
  return t;
}

void poseTo7(const Eigen::Isometry3d& t, double* v) {
  Eigen::Quaterniond q(t.linear());
  if (q.w() < 0) q.coeffs() *= -1;  // one sign for the same rotation
  v[0] = t.translation().x();
  v[1] = t.translation().y();
  v[2] = t.translation().z();
  v[3] = q.w();
  v[4] = q.x();
  v[5] = q.y();
  v[6] = q.z();
}

double clampd(double v, double lo, double hi) { return std::min(hi, std::max(lo, v)); }

}  // namespace

KitchenEnv::KitchenEnv(WorldSpec spec, int image_size)
    : WorldEnv(std::move(spec), image_size),
      arm_(UrdfModel::load(spec_.kitchen.arm_urdf)),
      scene_(UrdfModel::load(spec_.kitchen.scene_urdf)) {
  if (spec_.type != WorldType::Kitchen) throw core::InvalidInput(spec_.file + ": not a kitchen world");
  const KitchenSpec& k = spec_.kitchen;
  const std::string where = spec_.file + ": kitchen";

  // The controlled chain, its home pose and the fingers.
  kin_ = std::make_unique<ArmKinematics>(arm_, k.base_link, k.tip_link, where + ".tip_link");
  if (arm_.links()[0].name != k.base_link)
    throw core::ConfigError(where + ".base_link", "'" + k.base_link + "' is not the root link of " + arm_.file() +
                                                " (the root is '" + arm_.links()[0].name + "')");
  if (static_cast<int>(k.home.size()) != kin_->dof())
    throw core::ConfigError(where + ".home", "expected " + std::to_string(kin_->dof()) + " values (the chain " +
                                           k.base_link + " -> " + k.tip_link + "), got " + std::to_string(k.home.size()));
  home_ = Eigen::Map<const Eigen::VectorXd>(k.home.data(), kin_->dof());
  for (int i = 0; i < kin_->dof(); ++i)
    if (home_[i] < kin_->lower()[i] || home_[i] > kin_->upper()[i])
      throw core::ConfigError(where + ".home[" + std::to_string(i) + "]",
                        std::to_string(home_[i]) + " is outside the limits of joint '" +
                            arm_.joints()[kin_->jointIndices()[i]].name + "'");
  for (const std::string& f : k.finger_joints) {
    const int j = arm_.requireJoint(f, where + ".finger_joints");
    if (arm_.joints()[j].type != JointType::Prismatic)
      throw core::ConfigError(where + ".finger_joints", "joint '" + f + "' is not prismatic");
    finger_joint_.push_back(j);
  }
  for (size_t j = 0; j < arm_.joints().size(); ++j) {
    const JointType t = arm_.joints()[j].type;
    if (t == JointType::Fixed) continue;
    const bool on_chain = std::count(kin_->jointIndices().begin(), kin_->jointIndices().end(), static_cast<int>(j)) > 0;
    const bool finger = std::count(finger_joint_.begin(), finger_joint_.end(), static_cast<int>(j)) > 0;
    if (!on_chain && !finger)
      throw core::ConfigError(where, "joint '" + arm_.joints()[j].name + "' of " + arm_.file() +
                                   " is neither on the chain to " + k.tip_link + " nor in finger_joints");
  }

  // Objects: every movable joint of the scene is one object.
  std::vector<bool> used(scene_.joints().size(), false);
  for (size_t i = 0; i < k.objects.size(); ++i) {
    const KitchenObject& o = k.objects[i];
    const std::string ow = where + ".objects[" + std::to_string(i) + "] (" + o.name + ")";
    const int j = scene_.requireJoint(o.joint, ow + ".joint");
    const ModelJoint& mj = scene_.joints()[j];
    if (mj.type == JointType::Fixed) throw core::ConfigError(ow + ".joint", "joint '" + o.joint + "' is fixed");
    if ((mj.type == JointType::Floating) != (o.rule == KitchenRule::XyDistance))
      throw core::ConfigError(ow, "xy_distance is the rule of free (floating) objects, and only of them");
    if (used[j]) throw core::ConfigError(ow + ".joint", "joint '" + o.joint + "' belongs to another object");
    used[j] = true;
    object_joint_.push_back(j);
    object_offset_.push_back(state_size_);
    if (mj.type == JointType::Floating) {
      for (const char* n : kFreeNames) joint_names_.push_back(o.name + "." + n);
      state_size_ += 7;
    } else {
      joint_names_.push_back(o.name);
      state_size_ += 1;
    }
    indicator_link_.push_back(o.indicator_link.empty() ? -1 : scene_.requireLink(o.indicator_link, ow + ".indicator.link"));
  }
  for (size_t j = 0; j < scene_.joints().size(); ++j)
    if (!used[j] && scene_.joints()[j].type != JointType::Fixed)
      throw core::ConfigError(where + ".objects", "joint '" + scene_.joints()[j].name + "' of " + scene_.file() +
                                                " moves but is no object (every moving joint must be one)");
  arm_offset_ = state_size_;
  for (int j : kin_->jointIndices()) joint_names_.push_back(arm_.joints()[j].name);
  for (int j : finger_joint_) joint_names_.push_back(arm_.joints()[j].name);
  state_size_ = static_cast<int>(joint_names_.size());

  arm_base_ = Eigen::Translation3d(k.base_xyz[0], k.base_xyz[1], k.base_xyz[2]) *
              Eigen::AngleAxisd(k.base_yaw, Eigen::Vector3d::UnitZ());

  // The start state: objects at 0 (free objects at their URDF origin), the arm at home, open hand.
  start_.joints.assign(state_size_, 0.0);
  const UrdfModel::Values zero = scene_.zeroValues();
  for (size_t i = 0; i < k.objects.size(); ++i)
    if (scene_.joints()[object_joint_[i]].type == JointType::Floating)
      poseTo7(zero.free[object_joint_[i]], &start_.joints[object_offset_[i]]);
  for (int i = 0; i < kin_->dof(); ++i) start_.joints[arm_offset_ + i] = home_[i];
  for (size_t f = 0; f < finger_joint_.size(); ++f)
    start_.joints[arm_offset_ + kin_->dof() + f] = arm_.joints()[finger_joint_[f]].upper;
  {
    const Eigen::Isometry3d tcp = tcpPose(start_);
    start_.pose = core::Pose2{tcp.translation().x(), tcp.translation().y(),
                        std::atan2(tcp.linear()(1, 0), tcp.linear()(0, 0))};
  }
  spec_.start = start_.pose;

  // Goals: the start state with the goal's objects set (the arm at home or at arm_target).
  for (size_t g = 0; g < spec_.goals.size(); ++g) {
    core::WorldState s = start_;
    const KitchenGoalSpec& gs = k.goals[g];
    for (const auto& kv : gs.set) {
      const int i = kv.first;
      const ModelJoint& mj = scene_.joints()[object_joint_[i]];
      const std::string gw = spec_.file + ": goals[" + std::to_string(g) + "].set." + k.objects[i].name;
      if (mj.type == JointType::Floating) {
        s.joints[object_offset_[i]] = kv.second[0];
        s.joints[object_offset_[i] + 1] = kv.second[1];
      } else {
        if (mj.limited && (kv.second[0] < mj.lower || kv.second[0] > mj.upper))
          throw core::ConfigError(gw, std::to_string(kv.second[0]) + " is outside the limits [" + std::to_string(mj.lower) +
                                    ", " + std::to_string(mj.upper) + "] of joint '" + mj.name + "'");
        s.joints[object_offset_[i]] = kv.second[0];
      }
    }
    if (gs.has_arm_target) {
      Eigen::Isometry3d target = arm_base_ * kin_->fk(home_);
      target.translation() = Eigen::Vector3d(gs.arm_target[0], gs.arm_target[1], gs.arm_target[2]);
      IkOptions o;  // a picture only: a few millimetres are invisible at 64 x 64
      o.damping = 0.02;
      o.max_iterations = 500;
      o.position_tolerance = 0.003;
      o.rotation_tolerance = 0.02;
      o.nullspace_gain = 0.2;
      IkResult r = kin_->solve(arm_base_.inverse() * target, home_, o, &home_);
      if (!r.converged)
        throw core::ConfigError(spec_.file + ": goals[" + std::to_string(g) + "].arm_target",
                          "the arm cannot reach it with the hand pointing down (error " +
                              std::to_string(r.position_error) + " m)");
      for (int i = 0; i < kin_->dof(); ++i) s.joints[arm_offset_ + i] = r.q[i];
    }
    const Eigen::Isometry3d tcp = tcpPose(s);
    s.pose = core::Pose2{tcp.translation().x(), tcp.translation().y(), std::atan2(tcp.linear()(1, 0), tcp.linear()(0, 0))};
    spec_.goals[g].state = s;
  }

  // Physics.
  PhysicsOptions po;
  po.timestep = k.timestep;
  po.solver_iterations = k.solver_iterations;
  physics_ = std::make_unique<UrdfPhysics>(po);
  arm_id_ = physics_->addModel(arm_, arm_base_, UrdfPhysics::Role::Robot, true);
  scene_id_ = physics_->addModel(scene_, Eigen::Isometry3d::Identity(), UrdfPhysics::Role::Scene, false);

  // Rendering: the scene's static links in one part, every moving link its own part.
  view_ = std::make_unique<PrimitiveRenderer>(image_size, image_size, k.sky);
  view_->setCamera(Eigen::Vector3d(k.camera_eye[0], k.camera_eye[1], k.camera_eye[2]),
                   Eigen::Vector3d(k.camera_target[0], k.camera_target[1], k.camera_target[2]),
                   Eigen::Vector3d::UnitZ(), k.camera_fov_deg);
  const std::vector<Eigen::Isometry3d> scene_rest = scene_.linkPoses(Eigen::Isometry3d::Identity(), zero);
  std::vector<Shape> statics;
  scene_parts_.assign(scene_.links().size(), -1);
  for (size_t l = 0; l < scene_.links().size(); ++l) {
    const ModelLink& link = scene_.links()[l];
    if (link.visuals.empty()) continue;
    bool is_static = true;
    for (int x = static_cast<int>(l); x != 0; x = scene_.joints()[scene_.links()[x].parent_joint].parent_link)
      if (scene_.joints()[scene_.links()[x].parent_joint].type != JointType::Fixed) is_static = false;
    const bool indicator = std::count(indicator_link_.begin(), indicator_link_.end(), static_cast<int>(l)) > 0;
    if (is_static && !indicator) {
      for (Shape s : link.visuals) {
        s.pose = scene_rest[l] * s.pose;
        statics.push_back(s);
      }
    } else {
      scene_parts_[l] = view_->addPart(link.visuals);
    }
  }
  static_part_ = view_->addPart(statics);
  indicator_on_.assign(k.objects.size(), -1);
  for (size_t i = 0; i < k.objects.size(); ++i)
    if (indicator_link_[i] >= 0)
      indicator_on_[i] = view_->addPart(scene_.links()[indicator_link_[i]].visuals, k.objects[i].indicator_color);
  arm_parts_.assign(arm_.links().size(), -1);
  for (size_t l = 0; l < arm_.links().size(); ++l)
    if (!arm_.links()[l].visuals.empty()) arm_parts_[l] = view_->addPart(arm_.links()[l].visuals);

  placeAtStart();
}

KitchenEnv::~KitchenEnv() = default;

double KitchenEnv::stepSeconds() const {
  const KitchenSpec& k = spec_.kitchen;
  return k.timestep * k.frame_skip * k.action_repeat;
}

int KitchenEnv::objectOffset(const std::string& name) const {
  for (size_t i = 0; i < spec_.kitchen.objects.size(); ++i)
    if (spec_.kitchen.objects[i].name == name) return object_offset_[i];
  throw core::InvalidInput("no kitchen object '" + name + "'");
}

UrdfModel::Values KitchenEnv::armValues(const core::WorldState& s) const {
  UrdfModel::Values v = arm_.zeroValues();
  const int n = kin_->dof();
  for (int i = 0; i < n; ++i) v.q[kin_->jointIndices()[i]] = s.joints[arm_offset_ + i];
  for (size_t f = 0; f < finger_joint_.size(); ++f) v.q[finger_joint_[f]] = s.joints[arm_offset_ + n + f];
  return v;
}

UrdfModel::Values KitchenEnv::sceneValues(const core::WorldState& s) const {
  UrdfModel::Values v = scene_.zeroValues();
  for (size_t i = 0; i < object_joint_.size(); ++i) {
    const int j = object_joint_[i];
    if (scene_.joints()[j].type == JointType::Floating) v.free[j] = poseFrom7(&s.joints[object_offset_[i]]);
    else v.q[j] = s.joints[object_offset_[i]];
  }
  return v;
}

Eigen::Isometry3d KitchenEnv::tcpPose(const core::WorldState& s) const {
  Eigen::VectorXd q(kin_->dof());
  for (int i = 0; i < kin_->dof(); ++i) q[i] = s.joints[arm_offset_ + i];
  return arm_base_ * kin_->fk(q);
}

std::vector<Eigen::Isometry3d> KitchenEnv::armLinkPoses(const core::WorldState& s) const {
  if (static_cast<int>(s.joints.size()) != state_size_)
    throw core::InvalidInput("kitchen state has " + std::to_string(s.joints.size()) + " joint values, expected " +
                       std::to_string(state_size_));
  return arm_.linkPoses(arm_base_, armValues(s));
}

std::vector<Eigen::Isometry3d> KitchenEnv::sceneLinkPoses(const core::WorldState& s) const {
  if (static_cast<int>(s.joints.size()) != state_size_)
    throw core::InvalidInput("kitchen state has " + std::to_string(s.joints.size()) + " joint values, expected " +
                       std::to_string(state_size_));
  return scene_.linkPoses(Eigen::Isometry3d::Identity(), sceneValues(s));
}

bool KitchenEnv::objectOn(int i, const core::WorldState& s) const {
  const KitchenObject& o = spec_.kitchen.objects[i];
  return o.rule == KitchenRule::Threshold && s.joints[object_offset_[i]] > o.value;
}

core::WorldState KitchenEnv::readState() const {
  core::WorldState s;
  s.joints.assign(state_size_, 0.0);
  const UrdfModel::Values sv = physics_->values(scene_id_);
  for (size_t i = 0; i < object_joint_.size(); ++i) {
    const int j = object_joint_[i];
    if (scene_.joints()[j].type == JointType::Floating) poseTo7(sv.free[j], &s.joints[object_offset_[i]]);
    else s.joints[object_offset_[i]] = sv.q[j];
  }
  const int n = kin_->dof();
  for (int i = 0; i < n; ++i) s.joints[arm_offset_ + i] = physics_->jointValue(arm_id_, kin_->jointIndices()[i]);
  for (size_t f = 0; f < finger_joint_.size(); ++f)
    s.joints[arm_offset_ + n + f] = physics_->jointValue(arm_id_, finger_joint_[f]);
  const Eigen::Isometry3d tcp = tcpPose(s);
  s.pose = core::Pose2{tcp.translation().x(), tcp.translation().y(), std::atan2(tcp.linear()(1, 0), tcp.linear()(0, 0))};
  return s;
}

void KitchenEnv::setPhysics(const core::WorldState& s) {
  physics_->setValues(arm_id_, armValues(s));
  physics_->setValues(scene_id_, sceneValues(s));
  command_ = tcpPose(s);
}

void KitchenEnv::placeAtStart() {
  setPhysics(start_);
  physics_->setSeed(static_cast<unsigned long>(seed_));
  state_ = readState();
}

core::Observation KitchenEnv::step(const std::vector<float>& action) {
  core::checkAction(action, actionDim());
  if (spec_.kitchen.reset_each_episode && next_is_first_) placeAtStart();
  else advance(action);
  ++steps_;
  const bool first = next_is_first_;
  const bool last = steps_ % static_cast<std::uint64_t>(spec_.episode_length) == 0;
  next_is_first_ = last;
  return observe(first, last);
}

void KitchenEnv::advance(const std::vector<float>& a) {
  const KitchenSpec& k = spec_.kitchen;
  const core::WorldState before = state_;
  const int n = kin_->dof();
  const Eigen::Isometry3d base_inv = arm_base_.inverse();
  IkOptions ik;
  ik.damping = k.ik_damping;
  ik.nullspace_gain = k.nullspace_gain;
  ik.max_step = 0.2;
  const Eigen::Vector3d dp(a[0] * k.position_step, a[1] * k.position_step, a[2] * k.position_step);
  const Eigen::Matrix3d dR = (Eigen::AngleAxisd(a[5] * k.rotation_step, Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(a[4] * k.rotation_step, Eigen::Vector3d::UnitY()) *
                              Eigen::AngleAxisd(a[3] * k.rotation_step, Eigen::Vector3d::UnitX()))
                                 .toRotationMatrix();
  // Gripper: -1 fully open, +1 closed (each finger at its upper limit when open).
  std::vector<double> finger_target(finger_joint_.size());
  for (size_t f = 0; f < finger_joint_.size(); ++f) {
    const ModelJoint& mj = arm_.joints()[finger_joint_[f]];
    finger_target[f] = mj.lower + (mj.upper - mj.lower) * (1.0 - a[6]) / 2.0;
  }
  Eigen::VectorXd q(n), q_des(n);
  constexpr double kMaxLead = 0.04, kMaxLeadAngle = 0.25;  // metres, radians
  for (int r = 0; r < k.action_repeat; ++r) {
    for (int i = 0; i < n; ++i) q[i] = physics_->jointValue(arm_id_, kin_->jointIndices()[i]);
    const Eigen::Isometry3d tcp = arm_base_ * kin_->fk(q);
    Eigen::Vector3d p = command_.translation() + dp;
    for (int d = 0; d < 3; ++d) p[d] = clampd(p[d], k.workspace[d], k.workspace[d + 3]);
    const Eigen::Vector3d lead = p - tcp.translation();
    if (lead.norm() > kMaxLead) p = tcp.translation() + lead * (kMaxLead / lead.norm());
    Eigen::Quaterniond qc(dR * command_.linear()), qt(tcp.linear());
    const double angle = qt.angularDistance(qc);
    if (angle > kMaxLeadAngle) qc = qt.slerp(kMaxLeadAngle / angle, qc);
    command_.translation() = p;
    command_.linear() = qc.normalized().toRotationMatrix();
    const Eigen::Isometry3d& target = command_;
    const Eigen::Isometry3d target_base = base_inv * target;
    q_des = q;
    for (int it = 0; it < 3; ++it) q_des = kin_->clampToLimits(q_des + kin_->dlsStep(q_des, target_base, ik, &home_), 0.01);
    for (int s = 0; s < k.frame_skip; ++s) {
      for (int i = 0; i < n; ++i) {
        const int j = kin_->jointIndices()[i];
        const double vmax = arm_.joints()[j].velocity > 0 ? arm_.joints()[j].velocity : 1.0;
        const double qi = physics_->jointValue(arm_id_, j);
        physics_->setJointVelocity(arm_id_, j, clampd(k.joint_gain * (q_des[i] - qi), -vmax, vmax));
      }
      for (size_t f = 0; f < finger_joint_.size(); ++f) {
        const int j = finger_joint_[f];
        const double vmax = arm_.joints()[j].velocity > 0 ? arm_.joints()[j].velocity : 0.2;
        const double x = physics_->jointValue(arm_id_, j);
        physics_->setJointVelocity(arm_id_, j, clampd(k.joint_gain * (finger_target[f] - x), -vmax, vmax));
      }
      physics_->step();
    }
  }
  core::WorldState after = readState();
  bool ok = physics_->finite();
  for (double v : after.joints) ok = ok && std::isfinite(v);
  // A free object thrown out of the kitchen is as bad a state as a non-finite one.
  for (size_t i = 0; i < object_joint_.size(); ++i)
    if (scene_.joints()[object_joint_[i]].type == JointType::Floating)
      ok = ok && Eigen::Map<const Eigen::Vector3d>(&after.joints[object_offset_[i]]).norm() < 5.0;
  if (!ok) {
    // A bad state is reported and undone, not propagated (design.md).
    ++physics_resets_;
    std::cerr << "[KitchenEnv] physics produced a non-finite state or threw an object out; restoring the previous state (reset #"
              << physics_resets_ << ")\n";
    setPhysics(before);
    state_ = readState();
    return;
  }
  state_ = after;
}

bool KitchenEnv::success(const core::Goal& goal, const core::WorldState& s) const {
  if (static_cast<int>(s.joints.size()) != state_size_ || static_cast<int>(goal.state.joints.size()) != state_size_)
    return false;
  for (size_t i = 0; i < spec_.kitchen.objects.size(); ++i) {
    const KitchenObject& o = spec_.kitchen.objects[i];
    const double* sv = &s.joints[object_offset_[i]];
    const double* gv = &goal.state.joints[object_offset_[i]];
    switch (o.rule) {
      case KitchenRule::Threshold:
        if ((sv[0] > o.value) != (gv[0] > o.value)) return false;
        break;
      case KitchenRule::Tolerance:
        if (!(std::abs(sv[0] - gv[0]) < o.value)) return false;
        break;
      case KitchenRule::XyDistance:
        if (!(std::hypot(sv[0] - gv[0], sv[1] - gv[1]) < o.value)) return false;
        break;
    }
  }
  return true;
}

void KitchenEnv::checkState(const core::WorldState& s) const {
  if (static_cast<int>(s.joints.size()) != state_size_)
    throw core::InvalidInput("kitchen state has " + std::to_string(s.joints.size()) + " joint values, expected " +
                       std::to_string(state_size_) + " (objects, then arm joints; see jointNames())");
  for (size_t i = 0; i < s.joints.size(); ++i)
    if (!std::isfinite(s.joints[i])) throw core::InvalidInput("kitchen state value " + joint_names_[i] + " is not finite");
}

core::Image KitchenEnv::renderState(const core::WorldState& s) {
  checkState(s);
  std::vector<PrimitiveRenderer::Item> items;
  items.reserve(48);
  items.push_back({static_part_, Eigen::Isometry3d::Identity()});
  const std::vector<Eigen::Isometry3d> sp = scene_.linkPoses(Eigen::Isometry3d::Identity(), sceneValues(s));
  for (size_t l = 0; l < sp.size(); ++l) {
    if (scene_parts_[l] < 0) continue;
    int part = scene_parts_[l];
    for (size_t i = 0; i < indicator_link_.size(); ++i)
      if (indicator_link_[i] == static_cast<int>(l) && objectOn(static_cast<int>(i), s)) part = indicator_on_[i];
    items.push_back({part, sp[l]});
  }
  const std::vector<Eigen::Isometry3d> ap = arm_.linkPoses(arm_base_, armValues(s));
  for (size_t l = 0; l < ap.size(); ++l)
    if (arm_parts_[l] >= 0) items.push_back({arm_parts_[l], ap[l]});
  return view_->render(items);
}

}  // namespace drs::sim

#include "dr_strategy/sim/kitchen_model.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <mutex>
#include <sstream>

#include "dr_strategy/core/error.hpp"

namespace drs::sim {

namespace {

// Collects urdfdom's console_bridge messages while a parse runs, so that the exception can say
// what urdfdom found wrong instead of pointing at the console.
class CaptureHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!messages.empty()) messages += "; ";
      messages += text;
    }
  }
  std::string messages;
};

std::mutex g_parse_mutex;

Eigen::Isometry3d toIso(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return t;
}

std::string linkList(const std::map<std::string, int>& m) {
  std::string s;
  for (const auto& kv : m) s += (s.empty() ? "" : ", ") + kv.first;
  return s;
}

bool finitePositive(double v) { return std::isfinite(v) && v > 0; }

Shape toShape(const urdf::GeometrySharedPtr& g, const urdf::Pose& origin, const std::string& where) {
  if (!g) throw core::ConfigError(where, "has no <geometry>");
  Shape s;
  s.pose = toIso(origin);
  switch (g->type) {
    case urdf::Geometry::BOX: {
      auto* b = static_cast<const urdf::Box*>(g.get());
      s.type = ShapeType::Box;
      s.size = Eigen::Vector3d(b->dim.x, b->dim.y, b->dim.z);
      if (!finitePositive(b->dim.x) || !finitePositive(b->dim.y) || !finitePositive(b->dim.z))
        throw core::ConfigError(where, "box size must be 3 positive numbers");
      break;
    }
    case urdf::Geometry::CYLINDER: {
      auto* c = static_cast<const urdf::Cylinder*>(g.get());
      s.type = ShapeType::Cylinder;
      s.size = Eigen::Vector3d(c->radius, c->length, 0);
      if (!finitePositive(c->radius) || !finitePositive(c->length))
        throw core::ConfigError(where, "cylinder radius and length must be positive");
      break;
    }
    case urdf::Geometry::SPHERE: {
      auto* sp = static_cast<const urdf::Sphere*>(g.get());
      s.type = ShapeType::Sphere;
      s.size = Eigen::Vector3d(sp->radius, 0, 0);
      if (!finitePositive(sp->radius)) throw core::ConfigError(where, "sphere radius must be positive");
      break;
    }
    case urdf::Geometry::MESH:
      throw core::ConfigError(where, "mesh geometry '" + static_cast<const urdf::Mesh*>(g.get())->filename +
                                   "' is not supported (use box, cylinder or sphere)");
  }
  return s;
}

}  // namespace

UrdfModel UrdfModel::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw core::ConfigError(path, "cannot open the URDF file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), path);
}

UrdfModel UrdfModel::parse(const std::string& xml, const std::string& name) {
  urdf::ModelInterfaceSharedPtr m;
  std::string messages;
  {
    std::lock_guard<std::mutex> lock(g_parse_mutex);
    CaptureHandler capture;
    console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
    console_bridge::useOutputHandler(&capture);
    try {
      m = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      capture.messages += std::string(capture.messages.empty() ? "" : "; ") + e.what();
      m.reset();
    }
    console_bridge::useOutputHandler(previous);
    messages = capture.messages;
  }
  if (!m)
    throw core::ConfigError(name, "not a valid URDF" + (messages.empty() ? std::string() : " (urdfdom: " + messages + ")"));

  UrdfModel out;
  out.name_ = m->getName();
  out.file_ = name;
  out.xml_ = xml;
  auto root = m->getRoot();
  if (!root) throw core::ConfigError(name, "URDF has no root link");

  // Breadth-first from the root: parents before children, children in file order.
  std::vector<urdf::LinkConstSharedPtr> queue{root};
  for (size_t qi = 0; qi < queue.size(); ++qi) {
    urdf::LinkConstSharedPtr l = queue[qi];
    ModelLink link;
    link.name = l->name;
    const std::string where = name + ": link '" + l->name + "'";
    for (const auto& v : l->visual_array) {
      if (!v) continue;
      Shape s = toShape(v->geometry, v->origin, where + " <visual>");
      urdf::MaterialSharedPtr mat = v->material;
      if (!mat && !v->material_name.empty()) mat = m->getMaterial(v->material_name);
      if (mat) s.color = Color{mat->color.r, mat->color.g, mat->color.b};
      link.visuals.push_back(s);
    }
    for (const auto& c : l->collision_array)
      if (c) link.collisions.push_back(toShape(c->geometry, c->origin, where + " <collision>"));
    if (l->inertial) {
      const auto& in = *l->inertial;
      link.mass = in.mass;
      Eigen::Matrix3d I;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      Eigen::Isometry3d o = toIso(in.origin);
      link.com = o.translation();
      link.inertia = o.linear() * I * o.linear().transpose();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(link.inertia);
      if (!(in.mass > 0) || !std::isfinite(in.mass) || eig.eigenvalues().minCoeff() <= 0)
        throw core::ConfigError(where + " <inertial>", "mass must be positive and the inertia positive definite");
    }
    const int index = static_cast<int>(out.links_.size());
    out.link_index_[link.name] = index;
    if (auto pj = l->parent_joint) {
      ModelJoint j;
      j.name = pj->name;
      const std::string jwhere = name + ": joint '" + pj->name + "'";
      j.parent_link = out.link_index_.at(pj->parent_link_name);
      j.child_link = index;
      j.origin = toIso(pj->parent_to_joint_origin_transform);
      Eigen::Vector3d axis(pj->axis.x, pj->axis.y, pj->axis.z);
      switch (pj->type) {
        case urdf::Joint::FIXED: j.type = JointType::Fixed; break;
        case urdf::Joint::REVOLUTE: j.type = JointType::Revolute; j.limited = true; break;
        case urdf::Joint::CONTINUOUS: j.type = JointType::Revolute; break;
        case urdf::Joint::PRISMATIC: j.type = JointType::Prismatic; j.limited = true; break;
        case urdf::Joint::FLOATING: j.type = JointType::Floating; break;
        default: throw core::ConfigError(jwhere, "joint type not supported (use fixed, revolute, continuous, prismatic or floating)");
      }
      if (j.type == JointType::Revolute || j.type == JointType::Prismatic) {
        if (!(axis.norm() > 1e-9)) throw core::ConfigError(jwhere, "axis must be non-zero");
        j.axis = axis.normalized();
      }
      if (pj->limits) {
        j.lower = pj->limits->lower;
        j.upper = pj->limits->upper;
        j.effort = pj->limits->effort;
        j.velocity = pj->limits->velocity;
        if (j.limited && !(j.lower <= j.upper))
          throw core::ConfigError(jwhere, "limit lower " + std::to_string(j.lower) + " > upper " + std::to_string(j.upper));
      }
      if (pj->dynamics) {
        j.damping = pj->dynamics->damping;
        j.friction = pj->dynamics->friction;
        if (j.damping < 0 || j.friction < 0) throw core::ConfigError(jwhere, "damping and friction must be >= 0");
      }
      if (j.type != JointType::Fixed && j.type != JointType::Floating && link.mass <= 0)
        throw core::ConfigError(name + ": link '" + l->name + "'", "a moving link needs an <inertial> with a positive mass");
      if (j.type == JointType::Floating && link.mass <= 0)
        throw core::ConfigError(name + ": link '" + l->name + "'", "a free link needs an <inertial> with a positive mass");
      link.parent_joint = static_cast<int>(out.joints_.size());
      out.joint_index_[j.name] = link.parent_joint;
      out.joints_.push_back(j);
    }
    out.links_.push_back(link);
    for (const auto& c : l->child_links) queue.push_back(c);
  }
  return out;
}

int UrdfModel::linkIndex(const std::string& n) const {
  auto it = link_index_.find(n);
  return it == link_index_.end() ? -1 : it->second;
}

int UrdfModel::jointIndex(const std::string& n) const {
  auto it = joint_index_.find(n);
  return it == joint_index_.end() ? -1 : it->second;
}

int UrdfModel::requireLink(const std::string& n, const std::string& where) const {
  int i = linkIndex(n);
  if (i < 0) throw core::ConfigError(where, "no link '" + n + "' in " + file_ + " (links: " + linkList(link_index_) + ")");
  return i;
}

int UrdfModel::requireJoint(const std::string& n, const std::string& where) const {
  int i = jointIndex(n);
  if (i < 0) throw core::ConfigError(where, "no joint '" + n + "' in " + file_ + " (joints: " + linkList(joint_index_) + ")");
  return i;
}

UrdfModel::Values UrdfModel::zeroValues() const {
  Values v;
  v.q.assign(joints_.size(), 0.0);
  v.free.assign(joints_.size(), Eigen::Isometry3d::Identity());
  for (size_t i = 0; i < joints_.size(); ++i)
    if (joints_[i].type == JointType::Floating) v.free[i] = joints_[i].origin;
  return v;
}

Eigen::Isometry3d UrdfModel::jointMotion(const ModelJoint& j, double q) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  if (j.type == JointType::Revolute) t.linear() = Eigen::AngleAxisd(q, j.axis).toRotationMatrix();
  else if (j.type == JointType::Prismatic) t.translation() = q * j.axis;
  return t;
}

std::vector<Eigen::Isometry3d> UrdfModel::linkPoses(const Eigen::Isometry3d& root, const Values& v) const {
  std::vector<Eigen::Isometry3d> out(links_.size());
  out[0] = root;
  for (size_t i = 1; i < links_.size(); ++i) {
    const ModelJoint& j = joints_[links_[i].parent_joint];
    const int ji = links_[i].parent_joint;
    if (j.type == JointType::Floating) out[i] = out[j.parent_link] * v.free[ji];
    else out[i] = out[j.parent_link] * j.origin * jointMotion(j, v.q[ji]);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------

ArmKinematics::ArmKinematics(const UrdfModel& model, const std::string& base_link,
                             const std::string& tip_link, const std::string& where)
    : model_(&model) {
  const int base = model.requireLink(base_link, where);
  int l = model.requireLink(tip_link, where);
  std::vector<int> path;  // joints tip -> base
  while (l != base) {
    const int ji = model.links()[l].parent_joint;
    if (ji < 0)
      throw core::ConfigError(where, "link '" + tip_link + "' does not descend from link '" + base_link + "' in " + model.file());
    path.push_back(ji);
    l = model.joints()[ji].parent_link;
  }
  Eigen::Isometry3d acc = Eigen::Isometry3d::Identity();
  for (auto it = path.rbegin(); it != path.rend(); ++it) {
    const ModelJoint& j = model.joints()[*it];
    acc = acc * j.origin;
    if (j.type == JointType::Fixed) continue;
    if (j.type == JointType::Floating)
      throw core::ConfigError(where, "joint '" + j.name + "' on the arm chain is floating");
    pre_.push_back(acc);
    acc = Eigen::Isometry3d::Identity();
    joints_.push_back(*it);
  }
  post_ = acc;
  if (joints_.empty()) throw core::ConfigError(where, "the chain " + base_link + " -> " + tip_link + " has no movable joint");
  const int n = dof();
  lower_.resize(n);
  upper_.resize(n);
  const double inf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    const ModelJoint& j = model.joints()[joints_[i]];
    lower_[i] = j.limited ? j.lower : -inf;
    upper_[i] = j.limited ? j.upper : inf;
  }
}

Eigen::Isometry3d ArmKinematics::fk(const Eigen::VectorXd& q) const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < dof(); ++i) t = t * pre_[i] * UrdfModel::jointMotion(model_->joints()[joints_[i]], q[i]);
  return t * post_;
}

Eigen::MatrixXd ArmKinematics::jacobian(const Eigen::VectorXd& q, Eigen::Isometry3d* tip) const {
  const int n = dof();
  std::vector<Eigen::Vector3d> axes(n), origins(n);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < n; ++i) {
    const ModelJoint& j = model_->joints()[joints_[i]];
    t = t * pre_[i];
    axes[i] = t.linear() * j.axis;
    origins[i] = t.translation();
    t = t * UrdfModel::jointMotion(j, q[i]);
  }
  t = t * post_;
  Eigen::MatrixXd J(6, n);
  const Eigen::Vector3d p = t.translation();
  for (int i = 0; i < n; ++i) {
    if (model_->joints()[joints_[i]].type == JointType::Revolute) {
      J.block<3, 1>(0, i) = axes[i].cross(p - origins[i]);
      J.block<3, 1>(3, i) = axes[i];
    } else {
      J.block<3, 1>(0, i) = axes[i];
      J.block<3, 1>(3, i).setZero();
    }
  }
  if (tip) *tip = t;
  return J;
}

Eigen::Matrix<double, 6, 1> poseError(const Eigen::Isometry3d& current, const Eigen::Isometry3d& target) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = target.translation() - current.translation();
  Eigen::AngleAxisd aa(target.linear() * current.linear().transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

Eigen::VectorXd ArmKinematics::dlsStep(const Eigen::VectorXd& q, const Eigen::Isometry3d& target,
                                       const IkOptions& o, const Eigen::VectorXd* posture) const {
  Eigen::Isometry3d tip;
  Eigen::MatrixXd J = jacobian(q, &tip);
  Eigen::Matrix<double, 6, 1> e = poseError(tip, target);
  // Weight rotation so that metres and radians are comparable.
  J.bottomRows<3>() *= o.rotation_weight;
  e.tail<3>() *= o.rotation_weight;
  Eigen::Matrix<double, 6, 6> A = J * J.transpose();
  A.diagonal().array() += o.damping * o.damping;
  Eigen::MatrixXd Jpinv = J.transpose() * A.ldlt().solve(Eigen::Matrix<double, 6, 6>::Identity());
  Eigen::VectorXd dq = Jpinv * e;
  if (posture && o.nullspace_gain > 0) {
    Eigen::MatrixXd N = Eigen::MatrixXd::Identity(dof(), dof()) - Jpinv * J;
    dq += N * (o.nullspace_gain * (*posture - q));
  }
  const double m = dq.cwiseAbs().maxCoeff();
  if (m > o.max_step) dq *= o.max_step / m;
  return dq;
}

Eigen::VectorXd ArmKinematics::clampToLimits(const Eigen::VectorXd& q, double margin) const {
  Eigen::VectorXd out = q;
  for (int i = 0; i < dof(); ++i) {
    double lo = lower_[i] + margin, hi = upper_[i] - margin;
    if (lo > hi) lo = hi = (lower_[i] + upper_[i]) / 2;
    out[i] = std::min(hi, std::max(lo, q[i]));
  }
  return out;
}

IkResult ArmKinematics::solve(const Eigen::Isometry3d& target, const Eigen::VectorXd& q0,
                              const IkOptions& o, const Eigen::VectorXd* posture) const {
  IkResult r;
  r.q = clampToLimits(q0);
  for (r.iterations = 0; r.iterations <= o.max_iterations; ++r.iterations) {
    Eigen::Matrix<double, 6, 1> e = poseError(fk(r.q), target);
    r.position_error = e.head<3>().norm();
    r.rotation_error = e.tail<3>().norm();
    if (r.position_error < o.position_tolerance && r.rotation_error < o.rotation_tolerance) {
      r.converged = true;
      break;
    }
    if (r.iterations == o.max_iterations) break;
    r.q = clampToLimits(r.q + dlsStep(r.q, target, o, posture));
  }
  return r;
}

}  // namespace drs::sim

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <iostream>
#include <random>

#include "dr_strategy/core/error.hpp"
#include "dr_strategy/sim/kitchen_env.hpp"
#include "dr_strategy/sim/make_env.hpp"

using namespace drs;
using namespace drs::sim;

namespace {

std::string worlds() { return DRS_WORLDS_DIR; }

std::string pandaXml() {
  return UrdfModel::load(worlds() + "/kitchen/panda.urdf").xml();
}

// A kitchen whose episodes do not reset, for scripts longer than one episode.
std::unique_ptr<KitchenEnv> kitchen(int size = 64, bool reset_each_episode = false) {
  WorldSpec spec = WorldSpec::load(worlds() + "/kitchen.yaml");
  spec.kitchen.reset_each_episode = reset_each_episode;
  if (!reset_each_episode) spec.episode_length = 100000;
  return std::make_unique<KitchenEnv>(std::move(spec), size);
}

double clamp1(double v) { return std::max(-1.0, std::min(1.0, v)); }

// Drives the tcp through waypoints with the env's own action interface (no privileged access to
// the physics): translation proportional to the position error, rotation to the orientation
// error against a wanted orientation, gripper as given.
class Script {
 public:
  explicit Script(KitchenEnv& env) : env_(env) {
    down_ = env.tcpPose(env.state()).linear();  // the home orientation: hand pointing down
    const KitchenSpec& k = env.spec().kitchen;
    per_step_ = k.position_step * k.action_repeat;
    rot_per_step_ = k.rotation_step * k.action_repeat;
  }
  // Moves until the tcp is within `tol` of `p` (yaw `yaw` about world z from the home
  // orientation) or `max_steps` pass; returns false on timeout.
  bool moveTo(const Eigen::Vector3d& p, double yaw = 0.0, double gripper = 1.0, double tol = 0.006,
              int max_steps = 60) {
    return moveWith([&](const core::WorldState&) { return p; }, [&](const core::WorldState&) { return yaw; }, gripper,
                    [&](const core::WorldState& s) { return (env_.tcpPose(s).translation() - p).norm() < tol; },
                    max_steps);
  }
  // General form: target and yaw computed from the state each step, until `done`.
  bool moveWith(const std::function<Eigen::Vector3d(const core::WorldState&)>& target,
                const std::function<double(const core::WorldState&)>& yaw, double gripper,
                const std::function<bool(const core::WorldState&)>& done, int max_steps) {
    for (int i = 0; i < max_steps; ++i) {
      const core::WorldState s = env_.state();
      if (done(s)) return true;
      const Eigen::Isometry3d tcp = env_.tcpPose(s);
      const Eigen::Vector3d e = target(s) - tcp.translation();
      const Eigen::Matrix3d want = Eigen::AngleAxisd(yaw(s), Eigen::Vector3d::UnitZ()).toRotationMatrix() * down_;
      const Eigen::AngleAxisd r(want * tcp.linear().transpose());
      const Eigen::Vector3d re = r.angle() * r.axis();
      std::vector<float> a(7);
      const double gain = 1.5;  // > 1: full speed until close
      for (int d = 0; d < 3; ++d) a[d] = static_cast<float>(clamp1(gain * e[d] / per_step_));
      for (int d = 0; d < 3; ++d) a[3 + d] = static_cast<float>(clamp1(re[d] / rot_per_step_));
      a[6] = static_cast<float>(gripper);
      env_.step(a);
      ++steps_;
    }
    const bool ok = done(env_.state());
    if (!ok)
      std::cout << "[script] timeout: tcp " << env_.tcpPose(env_.state()).translation().transpose() << " target "
                << target(env_.state()).transpose() << "\n";
    return ok;
  }
  int steps() const { return steps_; }

 private:
  KitchenEnv& env_;
  Eigen::Matrix3d down_;
  double per_step_ = 0.04, rot_per_step_ = 0.1;
  int steps_ = 0;
};

Eigen::Vector3d v3(double x, double y, double z) { return Eigen::Vector3d(x, y, z); }

int goalIndex(const core::Env& env, const std::string& name) {
  for (size_t i = 0; i < env.goals().size(); ++i)
    if (env.goals()[i].name == name) return static_cast<int>(i);
  ADD_FAILURE() << "no goal " << name;
  return 0;
}

// The values of every object but `except`, to check that a script left them alone.
std::vector<double> otherObjects(const KitchenEnv& env, const core::WorldState& s, const std::string& except) {
  std::vector<double> out;
  for (const KitchenObject& o : env.spec().kitchen.objects) {
    if (o.name == except) continue;
    const int off = env.objectOffset(o.name);
    out.push_back(s.joints[off]);
    if (o.rule == KitchenRule::XyDistance) out.push_back(s.joints[off + 1]);
  }
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// URDF parsing and its errors

TEST(KitchenUrdf, ParsesThePandaFromItsUrdf) {
  UrdfModel m = UrdfModel::load(worlds() + "/kitchen/panda.urdf");
  EXPECT_EQ(m.name(), "panda");
  ArmKinematics k(m, "panda_link0", "panda_tcp", "test");
  ASSERT_EQ(k.dof(), 7);
  // Limits come from the URDF (franka_description values).
  EXPECT_DOUBLE_EQ(k.lower()[3], -3.0718);
  EXPECT_DOUBLE_EQ(k.upper()[3], -0.0698);
  EXPECT_DOUBLE_EQ(k.upper()[5], 3.7525);
  const ModelJoint& j1 = m.joints()[m.jointIndex("panda_joint1")];
  EXPECT_EQ(j1.type, JointType::Revolute);
  EXPECT_DOUBLE_EQ(j1.effort, 87);
  EXPECT_DOUBLE_EQ(j1.velocity, 2.175);
  EXPECT_EQ(m.joints()[m.jointIndex("panda_finger_joint1")].type, JointType::Prismatic);
  // At q = 0 the Panda is straight up: tcp at x = 0.0825 - 0.0825 + 0.088, z = 0.333 + 0.316 + 0.384 - 0.107 - 0.1034.
  Eigen::Isometry3d t = k.fk(Eigen::VectorXd::Zero(7));
  // (the URDF writes pi/2 as 1.5708, hence the tolerance)
  EXPECT_NEAR(t.translation().x(), 0.088, 1e-5);
  EXPECT_NEAR(t.translation().y(), 0.0, 1e-5);
  EXPECT_NEAR(t.translation().z(), 0.333 + 0.316 + 0.384 - 0.107 - 0.1034, 1e-5);
}

TEST(KitchenUrdf, RefusesBrokenUrdfs) {
  try {
    UrdfModel::parse("<robot name='x'><link name='a'/>", "broken.urdf");
    FAIL() << "accepted malformed XML";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("broken.urdf"), std::string::npos) << e.what();
  }
  // A joint that names a link the file does not have.
  const std::string missing =
      "<robot name='x'><link name='a'/><joint name='j' type='fixed'><parent link='a'/>"
      "<child link='ghost'/></joint></robot>";
  try {
    UrdfModel::parse(missing, "missing.urdf");
    FAIL() << "accepted a joint to a missing link";
  } catch (const core::ConfigError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("missing.urdf"), std::string::npos) << w;
    EXPECT_NE(w.find("ghost"), std::string::npos) << w;  // urdfdom's reason is passed on
  }
  // Meshes are refused by name.
  const std::string mesh =
      "<robot name='x'><link name='a'><visual><geometry><mesh filename='arm.dae'/></geometry></visual></link></robot>";
  EXPECT_THROW(UrdfModel::parse(mesh, "mesh.urdf"), core::ConfigError);
  try {
    UrdfModel::parse(mesh, "mesh.urdf");
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("arm.dae"), std::string::npos) << e.what();
  }
  // A missing file.
  EXPECT_THROW(UrdfModel::load("/nonexistent/arm.urdf"), core::ConfigError);
}

TEST(KitchenUrdf, RefusesAChainToAMissingLink) {
  UrdfModel m = UrdfModel::parse(pandaXml(), "panda.urdf");
  try {
    ArmKinematics k(m, "panda_link0", "panda_gripper_tip", "kitchen.yaml: kitchen.tip_link");
    FAIL() << "accepted a missing tip link";
  } catch (const core::ConfigError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("kitchen.tip_link"), std::string::npos) << w;
    EXPECT_NE(w.find("panda_gripper_tip"), std::string::npos) << w;
    EXPECT_NE(w.find("panda_hand"), std::string::npos) << w;  // lists the links there are
  }
  EXPECT_THROW(ArmKinematics(m, "panda_hand", "panda_link3", "x"), core::ConfigError);  // not a descendant
}

TEST(KitchenUrdf, WorldFileErrorsNameFieldAndValue) {
  const std::string text = [] {
    std::ifstream in(worlds() + "/kitchen.yaml");
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }();
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const size_t p = t.find(from);
    EXPECT_NE(p, std::string::npos) << from;
    return t.replace(p, from.size(), to);
  };
  // Paths in the text are relative to the world file: parse as if it were in worlds/.
  const std::string name = worlds() + "/kitchen_test.yaml";
  auto build = [&](const std::string& yaml) {
    WorldSpec s = WorldSpec::parse(yaml, name);
    KitchenEnv env(std::move(s), 32);
  };
  auto expectError = [&](const std::string& yaml, const std::string& field, const std::string& value) {
    try {
      build(yaml);
      ADD_FAILURE() << "accepted a world with a bad " << field;
    } catch (const core::ConfigError& e) {
      const std::string w = e.what();
      EXPECT_NE(w.find(field), std::string::npos) << w;
      EXPECT_NE(w.find(value), std::string::npos) << w;
    }
  };
  expectError(replaced("tip_link: panda_tcp", "tip_link: panda_nowhere"), "tip_link", "panda_nowhere");
  expectError(replaced("arm_urdf: kitchen/panda.urdf", "arm_urdf: kitchen/nothing.urdf"), "arm_urdf", "nothing.urdf");
  expectError(replaced("joint: hinge_door_joint", "joint: hinge_door_jiont"), "objects[6]", "hinge_door_jiont");
  expectError(replaced("set: {microwave: -0.75}", "set: {microwave: 2.5}"), "goals[4].set.microwave", "2.5");
  expectError(replaced("set: {bottom_burner: 0.8}", "set: {oven: 0.8}"), "goals[0].set.oven", "oven");
  expectError(replaced("arm_target: [0.3, 0.2, 0.4]", "arm_target: [3.0, 0.2, 0.4]"), "goals[4].arm_target", "reach");
  expectError(replaced("home: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]", "home: [0, 0, 0]"), "kitchen.home", "3");
  expectError(replaced("frame_skip: 16", "frame_skip: 0"), "frame_skip", "0");
}

// ---------------------------------------------------------------------------------------------
// Kinematics

TEST(KitchenIk, DampedLeastSquaresReachesTargetPoses) {
  UrdfModel m = UrdfModel::load(worlds() + "/kitchen/panda.urdf");
  ArmKinematics k(m, "panda_link0", "panda_tcp", "test");
  Eigen::VectorXd home(7);
  home << 0, -0.785, 0, -2.356, 0, 1.571, 0.785;
  const Eigen::Isometry3d start = k.fk(home);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  IkOptions o;
  o.damping = 0.02;
  o.max_iterations = 300;
  int reached = 0;
  for (int trial = 0; trial < 20; ++trial) {
    // Targets: poses of random reachable configurations near home (so a solution exists).
    Eigen::VectorXd q = home;
    for (int i = 0; i < 7; ++i) q[i] += 0.5 * u(rng);
    q = k.clampToLimits(q, 0.05);
    const Eigen::Isometry3d target = k.fk(q);
    IkResult r = k.solve(target, home, o, &home);
    if (r.converged) ++reached;
    const Eigen::Isometry3d got = k.fk(r.q);
    if (r.converged) {
      EXPECT_LT((got.translation() - target.translation()).norm(), 1e-3);
      EXPECT_LT(Eigen::AngleAxisd(got.linear() * target.linear().transpose()).angle(), 1e-2);
      EXPECT_TRUE(((r.q - k.clampToLimits(r.q)).array().abs() < 1e-12).all());
    }
  }
  EXPECT_GE(reached, 19);
  // A Cartesian target: 20 cm forward and 15 cm down from home with the hand pointing down.
  Eigen::Isometry3d t = start;
  t.translation() += Eigen::Vector3d(0.2, 0.1, -0.15);
  IkResult r = k.solve(t, home, o, &home);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.position_error, 1e-3);
  // The Jacobian matches finite differences of fk.
  Eigen::Isometry3d tip;
  Eigen::MatrixXd J = k.jacobian(home, &tip);
  for (int i = 0; i < 7; ++i) {
    Eigen::VectorXd dq = home;
    dq[i] += 1e-6;
    Eigen::Vector3d dp = (k.fk(dq).translation() - tip.translation()) / 1e-6;
    EXPECT_LT((dp - J.block<3, 1>(0, i)).norm(), 1e-4) << "joint " << i;
  }
}

TEST(KitchenEnv, ActionsMoveTheTcpThroughTheIkAndMotors) {
  auto env = kitchen();
  env->reset(0);
  const Eigen::Vector3d p0 = env->tcpPose(env->state()).translation();
  for (int i = 0; i < 5; ++i) env->step({0, 0, -1, 0, 0, 0, 1});
  const Eigen::Vector3d p1 = env->tcpPose(env->state()).translation();
  EXPECT_LT(p1.z() - p0.z(), -0.12);  // 5 steps x 2 env steps x 2 cm, minus servo lag
  EXPECT_NEAR(p1.x(), p0.x(), 0.01);
  EXPECT_NEAR(p1.y(), p0.y(), 0.01);
  // The gripper closed (+1).
  const int f = env->armOffset() + 7;
  EXPECT_LT(env->state().joints[f], 0.005);
  for (int i = 0; i < 5; ++i) env->step({0, 0, 0, 0, 0, 0, -1});
  EXPECT_GT(env->state().joints[f], 0.035);
  // Joint limits are respected even when pushed at them for long.
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1, 1);
  for (int i = 0; i < 300; ++i) env->step({u(rng), u(rng), u(rng), u(rng), u(rng), u(rng), u(rng)});
  const auto& k = env->kinematics();
  for (int i = 0; i < 7; ++i) {
    EXPECT_GE(env->state().joints[env->armOffset() + i], k.lower()[i] - 0.05) << i;
    EXPECT_LE(env->state().joints[env->armOffset() + i], k.upper()[i] + 0.05) << i;
  }
  EXPECT_EQ(env->physicsResets(), 0);
  EXPECT_THROW(env->step({0, 0, 0, 0, 0, 0}), core::InvalidInput);
  EXPECT_THROW(env->step({0, 0, 2, 0, 0, 0, 0}), core::InvalidInput);
}

// ---------------------------------------------------------------------------------------------
// The six single tasks, each done by a scripted controller through env.step().

class KitchenTask : public ::testing::Test {
 protected:
  void SetUp() override {
    env = kitchen();
    env->reset(0);
  }
  // Checks the goal is met, the others untouched, and prints the steps used.
  void expectDone(const std::string& goal, const std::string& object, Script& s) {
    const core::WorldState st = env->state();
    const core::Goal& g = env->goals()[goalIndex(*env, goal)];
    EXPECT_TRUE(env->success(g, st)) << goal << ": " << object << " = " << st.joints[env->objectOffset(object)];
    EXPECT_EQ(otherObjects(*env, st, object).size(), before.size());
    const std::vector<double> after = otherObjects(*env, st, object);
    for (size_t i = 0; i < after.size(); ++i) EXPECT_NEAR(after[i], before[i], 0.02) << goal << " moved object value " << i;
    // Other goals are not reached by accident (no goal is a subset of another single task).
    EXPECT_FALSE(env->success(env->goals()[goalIndex(*env, goal == "kettle" ? "microwave" : "kettle")], st));
    EXPECT_EQ(env->physicsResets(), 0);
    std::cout << "[ task ] " << goal << " done in " << s.steps() << " agent steps (" << object << " = "
              << st.joints[env->objectOffset(object)] << ")\n";
  }
  std::unique_ptr<KitchenEnv> env;
  std::vector<double> before;
};

TEST_F(KitchenTask, BottomBurner) {
  before = otherObjects(*env, env->state(), "bottom_burner");
  Script s(*env);
  const double y = 0.242, z = 0.084;  // beside the lever tip (knob at x = -0.50, lever towards -y)
  ASSERT_TRUE(s.moveTo(v3(-0.54, y, 0.2)));
  ASSERT_TRUE(s.moveTo(v3(-0.54, y, z)));
  s.moveTo(v3(-0.455, y, z), 0, 1, 0.006, 40);  // sweep the lever round
  s.moveTo(v3(-0.455, y, 0.2));
  expectDone("bottom_burner", "bottom_burner", s);
}

TEST_F(KitchenTask, LightSwitch) {
  before = otherObjects(*env, env->state(), "light_switch");
  Script s(*env);
  const double y = 0.27, z = 0.075;  // right of the switch (x = -0.64, slides towards -x)
  ASSERT_TRUE(s.moveTo(v3(-0.607, y, 0.2)));
  ASSERT_TRUE(s.moveTo(v3(-0.607, y, z)));
  s.moveTo(v3(-0.672, y, z), 0, 1, 0.006, 40);
  s.moveTo(v3(-0.62, y, 0.2));
  expectDone("light_switch", "light_switch", s);
}

TEST_F(KitchenTask, SlideCabinet) {
  before = otherObjects(*env, env->state(), "slide_cabinet");
  Script s(*env);
  const double y = 0.565, z = 0.51;  // left of the handle fin (x = 0.115 when closed), hand above it
  ASSERT_TRUE(s.moveTo(v3(0.085, 0.45, z)));
  ASSERT_TRUE(s.moveTo(v3(0.085, y, z)));
  s.moveTo(v3(0.31, y, z), 0, 1, 0.006, 40);
  s.moveTo(v3(0.31, 0.45, z));
  expectDone("slide_cabinet", "slide_cabinet", s);
}

// Doors: hook a finger between the handle bar and the door and follow the door's arc.
void openDoor(KitchenEnv& env, Script& s, const std::string& object, const Eigen::Vector3d& hinge, double axis_sign,
              const Eigen::Vector3d& hook, double goal, double z_tcp) {
  const int off = env.objectOffset(object);
  // Door angle a turns the door by axis_sign * a about +z.
  auto hookAt = [&](double a) {
    Eigen::Vector3d p = hinge + Eigen::AngleAxisd(axis_sign * a, Eigen::Vector3d::UnitZ()) * hook;
    p.z() = z_tcp;
    return p;
  };
  ASSERT_TRUE(s.moveTo(hookAt(0) + v3(0, 0, 0.08), 0, 1, 0.006, 60));
  ASSERT_TRUE(s.moveTo(hookAt(0), 0, 1, 0.004, 30));
  const double dir = goal > 0 ? 1 : -1;
  s.moveWith([&](const core::WorldState& st) { return hookAt(st.joints[off] + dir * 0.12); },
             [&](const core::WorldState& st) { return axis_sign * st.joints[off]; }, 1,
             [&](const core::WorldState& st) { return dir * (st.joints[off] - goal) > -0.02; }, 60);
  const double a = env.state().joints[off];
  s.moveTo(hookAt(a) + v3(0, 0, 0.1), axis_sign * a, 1, 0.01, 30);
}

TEST_F(KitchenTask, HingeCabinet) {
  before = otherObjects(*env, env->state(), "hinge_cabinet");
  Script s(*env);
  // Hinge at (-0.6, 0.588) turning about -z; the gap behind the handle at (0.32, -0.027) from it.
  openDoor(*env, s, "hinge_cabinet", v3(-0.6, 0.588, 0), -1, v3(0.32, -0.027, 0), 1.1, 0.482);
  expectDone("hinge_cabinet", "hinge_cabinet", s);
}

TEST_F(KitchenTask, Microwave) {
  before = otherObjects(*env, env->state(), "microwave");
  Script s(*env);
  openDoor(*env, s, "microwave", v3(0.55, 0.488, 0), -1, v3(-0.33, -0.027, 0), -0.8, 0.237);
  expectDone("microwave", "microwave", s);
}

TEST_F(KitchenTask, Kettle) {
  before = otherObjects(*env, env->state(), "kettle");
  Script s(*env);
  // Push the kettle with the side of the hand from the bottom right to the bottom left burner.
  const double y = 0.45, z = 0.03;
  ASSERT_TRUE(s.moveTo(v3(0.0, y, 0.25)));
  ASSERT_TRUE(s.moveTo(v3(0.0, y, z)));
  s.moveTo(v3(-0.33, y, z), 0, 1, 0.006, 60);
  s.moveTo(v3(-0.2, y, 0.25));
  expectDone("kettle", "kettle", s);
  EXPECT_GT(env->state().joints[env->objectOffset("kettle") + 3], 0.95);  // still upright (qw)
}

// ---------------------------------------------------------------------------------------------
// Success rule and determinism

TEST(KitchenSuccess, AllObjectsMustMatch) {
  auto env = kitchen(32);
  const core::WorldState start = env->reset(0).state;
  const int mw = env->objectOffset("microwave"), ls = env->objectOffset("light_switch");
  const int kt = env->objectOffset("kettle"), sc = env->objectOffset("slide_cabinet");
  const core::Goal& micro = env->goals()[goalIndex(*env, "microwave")];
  const core::Goal& light_slide = env->goals()[goalIndex(*env, "light_slide")];
  EXPECT_EQ(env->goals().size(), 12u);
  for (const core::Goal& g : env->goals()) {
    EXPECT_TRUE(env->success(g, g.state)) << g.name;
    EXPECT_FALSE(env->success(g, start)) << g.name << " is met at the start";
  }
  core::WorldState s = start;
  s.joints[mw] = -0.62;  // within 0.2 of -0.75
  EXPECT_TRUE(env->success(micro, s));
  s.joints[mw] = -0.5;
  EXPECT_FALSE(env->success(micro, s));
  s.joints[mw] = -0.75;
  s.joints[ls] = 0.05;  // light on: another object off its goal configuration
  EXPECT_FALSE(env->success(micro, s));
  // Thresholds: any value on the goal's side counts.
  s = start;
  s.joints[ls] = 0.04;
  s.joints[sc] = 0.13;
  EXPECT_TRUE(env->success(light_slide, s));
  s.joints[ls] = 0.03;
  EXPECT_FALSE(env->success(light_slide, s));
  // Kettle: planar distance.
  const core::Goal& kettle = env->goals()[goalIndex(*env, "kettle")];
  s = start;
  s.joints[kt] = -0.40;
  s.joints[kt + 1] = 0.5;
  s.joints[kt + 2] = 0.3;  // height does not matter
  EXPECT_TRUE(env->success(kettle, s));
  s.joints[kt] = -0.30;
  s.joints[kt + 1] = 0.40;
  EXPECT_TRUE(env->success(kettle, s));  // hypot(0.18, 0.05) = 0.187 < 0.2
  s.joints[kt] = -0.27;
  EXPECT_FALSE(env->success(kettle, s));  // hypot(0.21, 0.05) > 0.2
}

TEST(KitchenEnv, GoalImagesDifferAndRenderingIsPure) {
  auto env = kitchen(64);
  env->reset(0);
  const core::WorldState s0 = env->state();
  const core::Image start = env->renderState(s0);
  for (const core::Goal& g : env->goals()) {
    const core::Image img = env->renderState(g.state);
    int differing = 0;
    for (size_t i = 0; i < img.data.size(); ++i) differing += img.data[i] != start.data[i];
    EXPECT_GT(differing, 15) << g.name << " looks like the start";
  }
  EXPECT_EQ(env->state().joints, s0.joints);  // rendering goals did not move anything
  EXPECT_THROW(env->renderState(core::WorldState{}), core::InvalidInput);
}

TEST(KitchenEnv, DeterministicAndEpisodic) {
  auto run = [](std::uint64_t seed) {
    WorldSpec spec = WorldSpec::load(worlds() + "/kitchen.yaml");
    KitchenEnv env(std::move(spec), 64);
    env.reset(0);
    std::mt19937 rng(static_cast<unsigned>(seed));
    std::uniform_real_distribution<float> u(-1, 1);
    std::vector<core::Observation> obs;
    for (int i = 0; i < 80; ++i) obs.push_back(env.step({u(rng), u(rng), u(rng), u(rng), u(rng), u(rng), u(rng)}));
    return obs;
  };
  const auto a = run(1), b = run(1);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].image.data, b[i].image.data) << "step " << i;
    ASSERT_EQ(a[i].state.joints, b[i].state.joints) << "step " << i;
  }
  // Episodes of 75 steps; the step after the last restarts the kitchen.
  EXPECT_TRUE(a[74].is_last);
  EXPECT_FALSE(a[73].is_last);
  EXPECT_TRUE(a[75].is_first);
  WorldSpec spec = WorldSpec::load(worlds() + "/kitchen.yaml");
  KitchenEnv fresh(std::move(spec), 64);
  EXPECT_EQ(a[75].image.data, fresh.reset(0).image.data);
}

TEST(KitchenEnv, NearStartsAreRefusedWithTheReason) {
  auto env = kitchen(16);
  try {
    env->resetNear(env->goals()[0], 3.0, 0);
    ADD_FAILURE() << "the kitchen placed an agent near a goal";
  } catch (const core::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("no poses"), std::string::npos) << e.what();
  }
}

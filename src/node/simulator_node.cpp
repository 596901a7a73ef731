#include "dr_strategy/node/simulator_node.hpp"

#include <cmath>

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/JointState.h>
#include <tf2/LinearMath/Quaternion.h>
#include <visualization_msgs/MarkerArray.h>

#include "dr_strategy/core/error.hpp"
#include "dr_strategy/node/conversions.hpp"
#include "dr_strategy/sim/envs.hpp"
#include "dr_strategy/sim/kitchen_env.hpp"
#include "dr_strategy/sim/make_env.hpp"

namespace drs::node {

SimulatorParams SimulatorParams::fromParams(const ros::NodeHandle& pnh) {
  SimulatorParams p;
  pnh.param("world", p.world, p.world);
  pnh.param("image_size", p.image_size, p.image_size);
  pnh.param("seed", p.seed, p.seed);
  pnh.param("publish_clock", p.publish_clock, p.publish_clock);
  pnh.param("map_frame", p.map_frame, p.map_frame);
  pnh.param("odom_frame", p.odom_frame, p.odom_frame);
  pnh.param("base_frame", p.base_frame, p.base_frame);
  pnh.param("camera_frame", p.camera_frame, p.camera_frame);
  if (p.image_size < 8 || p.image_size > 1024)
    throw core::ConfigError(pnh.resolveName("image_size"), "expected 8..1024, got " + std::to_string(p.image_size));
  if (p.seed < 0) throw core::ConfigError(pnh.resolveName("seed"), "expected >= 0, got " + std::to_string(p.seed));
  return p;
}

namespace {
geometry_msgs::Quaternion toQuat(const tf2::Quaternion& q) {
  geometry_msgs::Quaternion m;
  m.x = q.x();
  m.y = q.y();
  m.z = q.z();
  m.w = q.w();
  return m;
}
geometry_msgs::TransformStamped toTf(const Eigen::Isometry3d& t, const std::string& parent,
                                    const std::string& child, const ros::Time& stamp) {
  geometry_msgs::TransformStamped m;
  m.header.stamp = stamp;
  m.header.frame_id = parent;
  m.child_frame_id = child;
  m.transform.translation.x = t.translation().x();
  m.transform.translation.y = t.translation().y();
  m.transform.translation.z = t.translation().z();
  Eigen::Quaterniond q(t.linear());
  m.transform.rotation.x = q.x();
  m.transform.rotation.y = q.y();
  m.transform.rotation.z = q.z();
  m.transform.rotation.w = q.w();
  return m;
}

// Each link's pose relative to its parent link, for tf (`poses` are world poses of every link).
std::vector<geometry_msgs::TransformStamped> linkTfs(const sim::UrdfModel& m, const std::vector<Eigen::Isometry3d>& poses,
                                                     bool fixed, const ros::Time& stamp) {
  std::vector<geometry_msgs::TransformStamped> out;
  for (size_t l = 1; l < m.links().size(); ++l) {
    const sim::ModelJoint& j = m.joints()[m.links()[l].parent_joint];
    if ((j.type == sim::JointType::Fixed) != fixed) continue;
    out.push_back(toTf(poses[j.parent_link].inverse() * poses[l], m.links()[j.parent_link].name, m.links()[l].name, stamp));
  }
  return out;
}

std_msgs::ColorRGBA rgba(const sim::Color& c, float a = 1.0f) {
  std_msgs::ColorRGBA m;
  m.r = c.r;
  m.g = c.g;
  m.b = c.b;
  m.a = a;
  return m;
}
}  // namespace

SimulatorNode::SimulatorNode(ros::NodeHandle nh, ros::NodeHandle pnh, const SimulatorParams& params)
    : params_(params), nh_(nh), pnh_(pnh), it_(nh) {
  sim::EnvOptions opt;
  opt.image_size = params_.image_size;
  env_ = sim::makeEnv(params_.world, opt);
  if (auto* w = dynamic_cast<sim::WorldEnv*>(env_.get())) camera_looks_down_ = w->spec().type == sim::WorldType::Rooms;
  if (auto* k = dynamic_cast<sim::KitchenEnv*>(env_.get())) {
    nh_.setParam("robot_description", k->armModel().xml());
    nh_.setParam("kitchen_description", k->sceneModel().xml());
    joint_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
    // Fixed links never move: publish them once, latched, with map -> world and map -> arm base.
    const ros::Time now(1.0);
    const core::WorldState s0 = k->state();
    std::vector<geometry_msgs::TransformStamped> st;
    st.push_back(toTf(Eigen::Isometry3d::Identity(), params_.map_frame, k->sceneModel().links()[0].name, now));
    st.push_back(toTf(k->armBase(), params_.map_frame, k->armModel().links()[0].name, now));
    auto arm = linkTfs(k->armModel(), k->armLinkPoses(s0), true, now);
    auto scene = linkTfs(k->sceneModel(), k->sceneLinkPoses(s0), true, now);
    st.insert(st.end(), arm.begin(), arm.end());
    st.insert(st.end(), scene.begin(), scene.end());
    // The fixed third-person camera, REP 103 optical axes (z forward, x right, y down).
    const sim::KitchenSpec& ks = k->spec().kitchen;
    const Eigen::Vector3d eye(ks.camera_eye[0], ks.camera_eye[1], ks.camera_eye[2]);
    const Eigen::Vector3d z = (Eigen::Vector3d(ks.camera_target[0], ks.camera_target[1], ks.camera_target[2]) - eye).normalized();
    const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
    Eigen::Isometry3d cam = Eigen::Isometry3d::Identity();
    cam.linear() << x, z.cross(x), z;
    cam.translation() = eye;
    st.push_back(toTf(cam, params_.map_frame, params_.camera_frame, now));
    static_tf_.sendTransform(st);
  }
  // As a ROS camera driver: camera/image_raw with camera/camera_info beside it, and every
  // image_transport plugin installed (compressed, theora) under camera/image_raw/<transport>.
  camera_pub_ = it_.advertiseCamera("camera/image_raw", 10);
  odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odom", 10);
  markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("world_markers", 1, true);
  if (params_.publish_clock) clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
  step_srv_ = pnh_.advertiseService("step", &SimulatorNode::onStep, this);
  reset_srv_ = pnh_.advertiseService("reset", &SimulatorNode::onReset, this);
  observe_srv_ = pnh_.advertiseService("observe", &SimulatorNode::onObserve, this);
  render_srv_ = pnh_.advertiseService("render_goal", &SimulatorNode::onRenderGoal, this);
  goals_srv_ = pnh_.advertiseService("eval_goals", &SimulatorNode::onEvalGoals, this);
  pnh_.setParam("world_name", env_->name());
  pnh_.setParam("image_size", params_.image_size);
  pnh_.setParam("action_dim", env_->actionDim());
  pnh_.setParam("episode_length", env_->episodeLength());
  pnh_.setParam("step_seconds", env_->stepSeconds());
  publishMarkers();
  core::Observation first = env_->reset(static_cast<std::uint64_t>(params_.seed));
  last_pose_ = first.state.pose;
  publish(first);
  ROS_INFO("simulator: world '%s' (%d goals, action dim %d, %dx%d images), step with %s",
           env_->name().c_str(), static_cast<int>(env_->goals().size()), env_->actionDim(),
           params_.image_size, params_.image_size, step_srv_.getService().c_str());
}

SimulatorNode::~SimulatorNode() = default;

dr_strategy::Observation SimulatorNode::publish(const core::Observation& obs) {
  const double dt = env_->stepSeconds();
  ros::Time stamp(1.0 + ticks_ * dt);
  if (params_.publish_clock) {
    rosgraph_msgs::Clock c;
    c.clock = stamp;
    clock_pub_.publish(c);
  }
  std_msgs::Header cam;
  cam.stamp = stamp;
  cam.frame_id = params_.camera_frame;
  dr_strategy::Observation msg = toObservationMsg(obs, cam);
  last_obs_ = msg;
  sensor_msgs::CameraInfo info;
  info.header = cam;
  info.width = obs.image.width;
  info.height = obs.image.height;
  double f = obs.image.height / 2.0;  // rooms: orthographic; see README (pixels per half window)
  if (auto* w = dynamic_cast<sim::WorldEnv*>(env_.get()); w && !camera_looks_down_) {
    const double fov = w->spec().type == sim::WorldType::Kitchen ? w->spec().kitchen.camera_fov_deg : w->spec().maze.fov_deg;
    f = (obs.image.height / 2.0) / std::tan(fov * M_PI / 360.0);
  }
  info.distortion_model = "plumb_bob";
  info.D = {0, 0, 0, 0, 0};
  info.K = {f, 0, obs.image.width / 2.0, 0, f, obs.image.height / 2.0, 0, 0, 1};
  info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.P = {f, 0, obs.image.width / 2.0, 0, 0, f, obs.image.height / 2.0, 0, 0, 0, 1, 0};
  camera_pub_.publish(msg.image, info);

  const core::Pose2& p = obs.state.pose;
  const bool kitchen = joint_pub_ != nullptr;
  std::vector<geometry_msgs::TransformStamped> tfs(kitchen ? 2 : 3);
  tfs[0].header.stamp = stamp;
  tfs[0].header.frame_id = params_.map_frame;
  tfs[0].child_frame_id = params_.odom_frame;
  tfs[0].transform.rotation.w = 1.0;
  tfs[1].header.stamp = stamp;
  tfs[1].header.frame_id = params_.odom_frame;
  tfs[1].child_frame_id = params_.base_frame;
  tfs[1].transform.translation.x = p.x;
  tfs[1].transform.translation.y = p.y;
  tf2::Quaternion qyaw;
  qyaw.setRPY(0, 0, p.yaw);
  tfs[1].transform.rotation = toQuat(qyaw);
  tf2::Quaternion qcam;
  if (kitchen) {
    // base_link follows the tcp; the kitchen camera is fixed in map (on /tf_static).
    publishKitchen(obs, stamp);
  } else if (camera_looks_down_) {
    tfs[2].header.stamp = stamp;
    tfs[2].header.frame_id = params_.base_frame;
    tfs[2].child_frame_id = params_.camera_frame;
    // World-aligned camera above the agent looking down: optical x = world +x, y = world -y.
    tf2::Quaternion down;
    down.setRPY(M_PI, 0, 0);
    tf2::Quaternion unyaw;
    unyaw.setRPY(0, 0, -p.yaw);
    qcam = unyaw * down;
    tfs[2].transform.translation.z = 2.0;
    tfs[2].transform.rotation = toQuat(qcam);
  } else {
    tfs[2].header.stamp = stamp;
    tfs[2].header.frame_id = params_.base_frame;
    tfs[2].child_frame_id = params_.camera_frame;
    // REP 103 optical frame: z forward, x right, y down.
    qcam.setRPY(-M_PI / 2, 0, -M_PI / 2);
    if (auto* w = dynamic_cast<sim::WorldEnv*>(env_.get())) tfs[2].transform.translation.z = w->spec().maze.camera_height;
    tfs[2].transform.rotation = toQuat(qcam);
  }
  tf_.sendTransform(tfs);

  nav_msgs::Odometry odom;
  odom.header.stamp = stamp;
  odom.header.frame_id = params_.odom_frame;
  odom.child_frame_id = params_.base_frame;
  odom.pose.pose.position.x = p.x;
  odom.pose.pose.position.y = p.y;
  odom.pose.pose.orientation = tfs[1].transform.rotation;
  const double c = std::cos(p.yaw), s = std::sin(p.yaw);
  const double dx = p.x - last_pose_.x, dy = p.y - last_pose_.y;
  odom.twist.twist.linear.x = (c * dx + s * dy) / dt;
  odom.twist.twist.linear.y = (-s * dx + c * dy) / dt;
  odom.twist.twist.angular.z = std::remainder(p.yaw - last_pose_.yaw, 2 * M_PI) / dt;
  odom_pub_.publish(odom);
  last_pose_ = p;
  return msg;
}

bool SimulatorNode::onStep(dr_strategy::Step::Request& req, dr_strategy::Step::Response& res) {
  try {
    core::Observation o = env_->step(req.action);
    ++ticks_;
    res.observation = publish(o);
    res.success = true;
  } catch (const std::exception& e) {
    res.success = false;
    res.message = e.what();
    ROS_WARN_THROTTLE(1.0, "simulator: step refused: %s", e.what());
  }
  return true;
}

bool SimulatorNode::onReset(dr_strategy::Reset::Request& req, dr_strategy::Reset::Response& res) {
  try {
    core::Observation o;
    if (req.near_radius != 0) {  // negative or NaN: refused by resetNear
      const int n = static_cast<int>(env_->goals().size());
      if (req.near_goal < 0 || req.near_goal >= n)
        throw core::InvalidInput("near_goal " + std::to_string(req.near_goal) + " out of range 0.." + std::to_string(n - 1));
      o = env_->resetNear(env_->goals()[req.near_goal], req.near_radius, req.seed);
    } else {
      o = env_->reset(req.seed);
    }
    ++ticks_;
    last_pose_ = o.state.pose;
    res.observation = publish(o);
    res.success = true;
  } catch (const std::exception& e) {
    res.success = false;
    res.message = e.what();
  }
  return true;
}

bool SimulatorNode::onObserve(dr_strategy::Observe::Request&, dr_strategy::Observe::Response& res) {
  res.observation = last_obs_;
  res.success = true;
  return true;
}

bool SimulatorNode::onRenderGoal(dr_strategy::RenderGoal::Request& req,
                                 dr_strategy::RenderGoal::Response& res) {
  try {
    core::WorldState s;
    const int n = static_cast<int>(env_->goals().size());
    if (req.goal_index >= 0) {
      if (req.goal_index >= n)
        throw core::InvalidInput("goal_index " + std::to_string(req.goal_index) + " out of range 0.." +
                           std::to_string(n - 1) + " (or -1 for a pose)");
      s = env_->goals()[req.goal_index].state;
    } else if (req.goal_index == -1) {
      if (!std::isfinite(req.pose.x) || !std::isfinite(req.pose.y) || !std::isfinite(req.pose.theta))
        throw core::InvalidInput("pose is not finite");
      s.pose = fromPoseMsg(req.pose);
      s.joints = req.joints;
    } else {
      throw core::InvalidInput("goal_index must be >= 0, or -1 to render at pose");
    }
    if (auto* w = dynamic_cast<sim::WorldEnv*>(env_.get())) w->checkState(s);
    std_msgs::Header h;
    h.stamp = ros::Time(1.0 + ticks_ * env_->stepSeconds());
    h.frame_id = params_.camera_frame;
    res.image = toImageMsg(env_->renderState(s), h);
    res.success = true;
  } catch (const std::exception& e) {
    res.success = false;
    res.message = e.what();
  }
  return true;
}

bool SimulatorNode::onEvalGoals(dr_strategy::EvalGoals::Request&, dr_strategy::EvalGoals::Response& res) {
  std_msgs::Header h;
  h.frame_id = params_.camera_frame;
  for (const core::Goal& g : env_->goals()) {
    dr_strategy::Goal m;
    m.name = g.name;
    m.pose = toPoseMsg(g.state.pose);
    m.joints = g.state.joints;
    m.image = toImageMsg(env_->renderState(g.state), h);
    res.goals.push_back(m);
  }
  res.step_limit = env_->goalStepLimit();
  res.trials = env_->goalTrials();
  if (auto* w = dynamic_cast<sim::WorldEnv*>(env_.get())) {
    res.position_l1 = w->spec().success.position_l1;
    res.heading_deg = w->spec().success.heading_deg;
  }
  return true;
}

void SimulatorNode::publishKitchen(const core::Observation& obs, const ros::Time& stamp) {
  auto* k = dynamic_cast<sim::KitchenEnv*>(env_.get());
  if (!k) return;
  sensor_msgs::JointState js;
  js.header.stamp = stamp;
  const auto& names = k->jointNames();
  const auto& objects = k->spec().kitchen.objects;
  // Object joints by their URDF joint names (free objects go to tf only), then the arm's.
  for (const sim::KitchenObject& o : objects) {
    if (o.rule == sim::KitchenRule::XyDistance) continue;
    js.name.push_back(o.joint);
    js.position.push_back(obs.state.joints[k->objectOffset(o.name)]);
  }
  for (size_t i = k->armOffset(); i < names.size(); ++i) {
    js.name.push_back(names[i]);
    js.position.push_back(obs.state.joints[i]);
  }
  joint_pub_.publish(js);
  auto tfs = linkTfs(k->armModel(), k->armLinkPoses(obs.state), false, stamp);
  auto scene = linkTfs(k->sceneModel(), k->sceneLinkPoses(obs.state), false, stamp);
  tfs.insert(tfs.end(), scene.begin(), scene.end());
  tf_.sendTransform(tfs);
}

void SimulatorNode::publishMarkers() {
  auto* w = dynamic_cast<sim::WorldEnv*>(env_.get());
  if (!w) return;
  visualization_msgs::MarkerArray arr;
  int id = 0;
  for (const sim::SceneBox& b : sim::sceneBoxes(w->spec())) {
    visualization_msgs::Marker m;
    m.header.frame_id = params_.map_frame;
    m.ns = b.kind == sim::BoxKind::Wall ? "walls" : b.kind == sim::BoxKind::Floor ? "floors" : "boxes";
    m.id = id++;
    m.type = visualization_msgs::Marker::CUBE;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.position.x = (b.min[0] + b.max[0]) / 2;
    m.pose.position.y = (b.min[1] + b.max[1]) / 2;
    m.pose.position.z = (b.min[2] + b.max[2]) / 2;
    m.pose.orientation.w = 1.0;
    m.scale.x = b.max[0] - b.min[0];
    m.scale.y = b.max[1] - b.min[1];
    m.scale.z = std::max(0.01, b.max[2] - b.min[2]);
    m.color = rgba(b.color);
    arr.markers.push_back(m);
  }
  for (const core::Goal& g : env_->goals()) {
    visualization_msgs::Marker m;
    m.header.frame_id = params_.map_frame;
    m.ns = "goals";
    m.id = id++;
    m.type = visualization_msgs::Marker::ARROW;
    m.pose.position.x = g.state.pose.x;
    m.pose.position.y = g.state.pose.y;
    m.pose.position.z = 0.1;
    tf2::Quaternion q;
    q.setRPY(0, 0, g.state.pose.yaw);
    m.pose.orientation = toQuat(q);
    m.scale.x = 0.8;
    m.scale.y = 0.2;
    m.scale.z = 0.2;
    m.color = rgba(sim::Color{1, 0, 0});
    arr.markers.push_back(m);
    visualization_msgs::Marker t = m;
    t.ns = "goal_labels";
    t.id = id++;
    t.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    t.text = g.name;
    t.pose.position.z = 1.5;
    t.pose.orientation = geometry_msgs::Quaternion();
    t.pose.orientation.w = 1.0;
    t.scale.z = 0.5;
    t.color = rgba(sim::Color{1, 1, 1});
    arr.markers.push_back(t);
  }
  markers_pub_.publish(arr);
}

}  // namespace drs::node

#include "dr_strategy/node/agent_node.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>
#include <iostream>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <nav_msgs/Path.h>
#include <visualization_msgs/MarkerArray.h>

#include "dr_strategy/Experience.h"
#include "dr_strategy/agent/learner.hpp"
#include "dr_strategy/core/error.hpp"
#include "dr_strategy/core/image.hpp"
#include "dr_strategy/node/conversions.hpp"

namespace drs {

namespace fs = std::filesystem;

namespace {
// The service response and the action result carry the same outcome fields.
template <typename Msg>
void copyOutcome(const agent::GoalTrace& t, Msg& m) {
  m.reached = t.end == agent::GoalEnd::Reached;
  m.steps = t.steps;
  m.landmark = t.landmark;
  m.switch_step = t.switch_step;
  m.distance = t.distance;
  m.highway_arrived = t.highway_arrived;
  m.message = t.message;
}
}  // namespace

AgentNodeParams AgentNodeParams::fromParams(const ros::NodeHandle& pnh) {
  AgentNodeParams p;
  pnh.param("mode", p.mode, p.mode);
  pnh.param("run", p.run, p.run);
  pnh.param("preset", p.preset, p.preset);
  pnh.param("agent", p.kind, p.kind);
  pnh.param("world", p.world, p.world);
  int frames = static_cast<int>(p.frames), seed = 0;
  pnh.param("frames", frames, frames);
  pnh.param("seed", seed, seed);
  pnh.param("threads", p.threads, p.threads);
  std::string set;
  if (pnh.getParam("set", p.overrides)) {
  } else if (pnh.getParam("set", set) && !set.empty()) {
    // A single string of space-separated overrides (convenient from launch files).
    std::string cur;
    for (char c : set + " ")
      if (c == ' ') {
        if (!cur.empty()) p.overrides.push_back(cur);
        cur.clear();
      } else {
        cur += c;
      }
  }
  pnh.param("simulator", p.simulator, p.simulator);
  pnh.param("max_steps", p.max_steps, p.max_steps);
  pnh.param("reach_distance", p.reach_distance, p.reach_distance);
  pnh.param("reload", p.reload, p.reload);
  pnh.param("exit_when_done", p.exit_when_done, p.exit_when_done);
  pnh.param("frame_id", p.frame_id, p.frame_id);
  pnh.param("viz_every", p.viz_every, p.viz_every);
  pnh.param("path_length", p.path_length, p.path_length);
  pnh.param("images_every", p.images_every, p.images_every);
  pnh.param("wait_for_subscribers", p.wait_for_subscribers, p.wait_for_subscribers);
  auto bad = [&](const char* n, const std::string& v, const char* want) {
    throw ConfigError(pnh.resolveName(n), std::string("expected ") + want + ", got " + v);
  };
  if (p.mode != "serve" && p.mode != "train") bad("mode", "'" + p.mode + "'", "serve or train");
  if (p.run.empty()) bad("run", "''", "a run directory");
  if (frames < 0) bad("frames", std::to_string(frames), ">= 0");
  if (seed < 0) bad("seed", std::to_string(seed), ">= 0");
  if (p.max_steps < 0) bad("max_steps", std::to_string(p.max_steps), ">= 0");
  if (!(p.reach_distance > 0)) bad("reach_distance", std::to_string(p.reach_distance), "> 0");
  if (p.viz_every < 1) bad("viz_every", std::to_string(p.viz_every), ">= 1");
  if (p.path_length < 2) bad("path_length", std::to_string(p.path_length), ">= 2");
  if (p.images_every < 1) bad("images_every", std::to_string(p.images_every), ">= 1");
  p.frames = static_cast<std::uint64_t>(frames);
  p.seed = static_cast<std::uint64_t>(seed);
  return p;
}

// ---------------------------------------------------------------------------------------------
// rviz: landmarks at the mean pose of the states assigned to them, coloured by curiosity; the
// trajectory; the current goal; decoded landmark images and the goal image; diagnostics.
struct AgentNode::Viz {
  ros::Publisher landmarks, path, goal, lm_images, goal_image, diagnostics;
  std::string frame;
  size_t path_length = 3000;
  std::vector<double> sx, sy;
  std::vector<std::uint64_t> count;
  std::deque<geometry_msgs::PoseStamped> poses;
  std::string node_name;

  Viz(ros::NodeHandle& pnh, const AgentNodeParams& p) : frame(p.frame_id), path_length(p.path_length) {
    ros::NodeHandle nh;
    landmarks = pnh.advertise<visualization_msgs::MarkerArray>("landmarks", 1, true);
    path = pnh.advertise<nav_msgs::Path>("trajectory", 1, true);
    goal = pnh.advertise<visualization_msgs::MarkerArray>("goal", 1, true);
    lm_images = pnh.advertise<sensor_msgs::Image>("landmark_images", 1, true);
    goal_image = pnh.advertise<sensor_msgs::Image>("goal_image", 1, true);
    diagnostics = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
    node_name = ros::this_node::getName();
  }

  void resetLandmarks(int n) {
    sx.assign(n, 0.0);
    sy.assign(n, 0.0);
    count.assign(n, 0);
  }
  void track(int landmark, const Pose2& p) {
    if (landmark >= 0 && landmark < static_cast<int>(count.size())) {
      sx[landmark] += p.x;
      sy[landmark] += p.y;
      ++count[landmark];
    }
    geometry_msgs::PoseStamped ps;
    ps.header.frame_id = frame;
    ps.pose.position.x = p.x;
    ps.pose.position.y = p.y;
    ps.pose.position.z = 0.05;
    ps.pose.orientation.z = std::sin(p.yaw / 2);
    ps.pose.orientation.w = std::cos(p.yaw / 2);
    poses.push_back(ps);
    while (poses.size() > path_length) poses.pop_front();
  }
  void clearPath() { poses.clear(); }
  int landmarksInUse() const { return static_cast<int>(std::count_if(count.begin(), count.end(), [](auto c) { return c > 0; })); }

  void publishPath() {
    nav_msgs::Path m;
    m.header.frame_id = frame;
    m.header.stamp = ros::Time::now();
    m.poses.assign(poses.begin(), poses.end());
    path.publish(m);
  }

  static std_msgs::ColorRGBA heat(double v, double a = 0.9) {
    // 0 -> blue, 0.5 -> green, 1 -> red.
    std_msgs::ColorRGBA c;
    v = std::clamp(v, 0.0, 1.0);
    c.r = static_cast<float>(std::clamp(2 * v - 0.5, 0.0, 1.0));
    c.g = static_cast<float>(1.0 - std::abs(2 * v - 1.0));
    c.b = static_cast<float>(std::clamp(1.5 - 2 * v, 0.0, 1.0));
    c.a = static_cast<float>(a);
    return c;
  }

  // Landmarks with states: a sphere (size by share of states) coloured by curiosity (relative to
  // the most curious), a label; the highway's target landmark gets a white ring.
  void publishLandmarks(const std::vector<double>& curiosity, int target) {
    visualization_msgs::MarkerArray arr;
    visualization_msgs::Marker clear;
    clear.action = visualization_msgs::Marker::DELETEALL;
    arr.markers.push_back(clear);
    const double cmax = curiosity.empty() ? 0 : *std::max_element(curiosity.begin(), curiosity.end());
    std::uint64_t total = 0;
    for (auto c : count) total += c;
    for (size_t l = 0; l < count.size(); ++l) {
      if (!count[l]) continue;
      visualization_msgs::Marker m;
      m.header.frame_id = frame;
      m.header.stamp = ros::Time::now();
      m.ns = "landmarks";
      m.id = static_cast<int>(l);
      m.type = visualization_msgs::Marker::SPHERE;
      m.pose.position.x = sx[l] / count[l];
      m.pose.position.y = sy[l] / count[l];
      m.pose.position.z = 0.5;
      m.pose.orientation.w = 1;
      const double share = static_cast<double>(count[l]) / std::max<std::uint64_t>(1, total);
      m.scale.x = m.scale.y = m.scale.z = 0.4 + 2.0 * std::sqrt(share);
      if (cmax > 0 && l < curiosity.size()) m.color = heat(curiosity[l] / cmax);
      else m.color.r = m.color.g = m.color.b = 0.7f, m.color.a = 0.9f;
      arr.markers.push_back(m);
      visualization_msgs::Marker t = m;
      t.ns = "landmark_labels";
      t.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
      t.text = std::to_string(l);
      t.pose.position.z = 1.6;
      t.scale.x = t.scale.y = 0;
      t.scale.z = 0.6;
      t.color.r = t.color.g = t.color.b = t.color.a = 1.0f;
      arr.markers.push_back(t);
      if (static_cast<int>(l) == target) {
        visualization_msgs::Marker r = m;
        r.ns = "highway_target";
        r.id = 0;
        r.type = visualization_msgs::Marker::CYLINDER;
        r.scale.x = r.scale.y = m.scale.x + 0.6;
        r.scale.z = 0.05;
        r.pose.position.z = 0.1;
        r.color.r = r.color.g = r.color.b = 1.0f;
        r.color.a = 0.8f;
        arr.markers.push_back(r);
      }
    }
    landmarks.publish(arr);
  }

  // The current goal: a green cylinder at the mean pose of the goal's landmark (where the agent
  // believes the goal is), or nothing when that landmark holds no tracked states.
  void publishGoal(int landmark, bool active) {
    visualization_msgs::MarkerArray arr;
    visualization_msgs::Marker clear;
    clear.action = visualization_msgs::Marker::DELETEALL;
    arr.markers.push_back(clear);
    if (active && landmark >= 0 && landmark < static_cast<int>(count.size()) && count[landmark]) {
      visualization_msgs::Marker m;
      m.header.frame_id = frame;
      m.header.stamp = ros::Time::now();
      m.ns = "goal";
      m.type = visualization_msgs::Marker::CYLINDER;
      m.pose.position.x = sx[landmark] / count[landmark];
      m.pose.position.y = sy[landmark] / count[landmark];
      m.pose.position.z = 1.0;
      m.pose.orientation.w = 1;
      m.scale.x = m.scale.y = 0.6;
      m.scale.z = 2.0;
      m.color.g = 1.0f;
      m.color.a = 0.7f;
      arr.markers.push_back(m);
      visualization_msgs::Marker t = m;
      t.ns = "goal_label";
      t.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
      t.text = "goal (landmark " + std::to_string(landmark) + ")";
      t.pose.position.z = 2.5;
      t.scale.z = 0.6;
      t.color.r = t.color.b = 1.0f;
      arr.markers.push_back(t);
    }
    goal.publish(arr);
  }

  void publishLandmarkImages(std::vector<Image> imgs) {
    if (imgs.empty()) return;
    for (auto& im : imgs) im = upscaleNearest(im, std::max(1, 64 / std::max(1, im.width)));
    std_msgs::Header h;
    h.stamp = ros::Time::now();
    h.frame_id = frame;
    lm_images.publish(toImageMsg(tile(imgs, 8, 2), h));
  }
  void publishGoalImage(const Image& img) {
    std_msgs::Header h;
    h.stamp = ros::Time::now();
    goal_image.publish(toImageMsg(upscaleNearest(img, std::max(1, 128 / std::max(1, img.width))), h));
  }

  void publishDiagnostics(const std::string& name, const std::string& message,
                          const std::vector<std::pair<std::string, std::string>>& kv) {
    diagnostic_msgs::DiagnosticArray arr;
    arr.header.stamp = ros::Time::now();
    diagnostic_msgs::DiagnosticStatus s;
    s.level = diagnostic_msgs::DiagnosticStatus::OK;
    s.name = node_name + ": " + name;
    s.message = message;
    s.hardware_id = "dr_strategy";
    for (const auto& [k, v] : kv) {
      diagnostic_msgs::KeyValue x;
      x.key = k;
      x.value = v;
      s.values.push_back(x);
    }
    arr.status.push_back(s);
    diagnostics.publish(arr);
  }
};

namespace {
std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}
}  // namespace

// ---------------------------------------------------------------------------------------------

AgentNode::AgentNode(ros::NodeHandle nh, ros::NodeHandle pnh, const AgentNodeParams& params)
    : params_(params), nh_(nh), pnh_(pnh) {
  viz_ = std::make_unique<Viz>(pnh_, params_);
  RosEnvParams ep;
  ep.simulator = params_.simulator;
  if (params_.mode == "serve") {
    agent_ = agent::loadRun(params_.run, params_.threads);
    ep.image_size = agent_->imageSize();
    env_ = std::make_unique<RosEnv>(nh_, ep);
    if (env_->actionDim() != agent_->actionDim())
      throw ConfigError(params_.run, "the run's agent acts in " + std::to_string(agent_->actionDim()) +
                                         " dimensions but simulator world '" + env_->name() + "' takes " +
                                         std::to_string(env_->actionDim()));
    viz_->resetLandmarks(agent_->numLandmarks());
    viz_->publishLandmarkImages(agent_->landmarkImages());
    loaded_pub_ = pnh_.advertise<std_msgs::String>("loaded_checkpoint", 1, true);
    std_msgs::String m;
    m.data = params_.run + "/checkpoint.pt (" + std::to_string(agent_->updates()) + " updates)";
    loaded_pub_.publish(m);
    server_ = std::make_unique<agent::GoalServer>(
        *env_, *agent_, [this] { return env_->observe(); }, [this](const std::string& p) { loadCheckpoint(p); });
    if (params_.reload) checkpoint_sub_ = nh_.subscribe("checkpoint", 1, &AgentNode::onCheckpoint, this);
  } else {
    ep.image_size = agent::runConfigs(trainOptions()).first.world_model.image_size;
    env_ = std::make_unique<RosEnv>(nh_, ep);
    experience_pub_ = nh_.advertise<dr_strategy::Experience>("experience", 100);
    checkpoint_pub_ = nh_.advertise<std_msgs::String>("checkpoint", 1, true);
  }
  service_ = nh_.advertiseService("reach_goal_image", &AgentNode::onService, this);
  action_ = std::make_unique<actionlib::SimpleActionServer<dr_strategy::ReachGoalImageAction>>(
      nh_, "reach_goal_image", [this](const dr_strategy::ReachGoalImageGoalConstPtr& g) { onAction(g); }, false);
  action_->start();
  ROS_INFO("dr_strategy: %s mode on '%s' (run %s), service and action %s", params_.mode.c_str(),
           env_->name().c_str(), params_.run.c_str(), service_.getService().c_str());
}

AgentNode::~AgentNode() {
  if (action_) action_->shutdown();
}

Image AgentNode::goalImage(const sensor_msgs::Image& msg) const {
  try {
    return fromImageMsg(msg, agent_->imageSize());
  } catch (const InvalidInput& e) {
    throw InvalidInput(std::string("goal image refused: ") + e.what());
  }
}

agent::GoalLimits AgentNode::limits(int max_steps, double reach_distance) const {
  agent::GoalLimits l;
  l.max_steps = max_steps > 0 ? max_steps : params_.max_steps;  // 0 (both): the world's
  l.reach_distance = reach_distance == 0 ? params_.reach_distance : reach_distance;
  return l;
}

agent::ServeResult AgentNode::serveGoal(agent::GoalCaller caller, const sensor_msgs::Image& msg, int max_steps,
                                        double reach_distance, const std::function<bool()>& stop,
                                        const std::function<void(const agent::ActInfo&, int, const Pose2&)>& feedback) {
  const Image goal = goalImage(msg);
  agent::ServeResult r = server_->serve(caller, agent::GoalTarget{goal, std::nullopt}, limits(max_steps, reach_distance), stop,
                                        [&](const agent::GoalStep& s) {
                                          std::lock_guard<std::mutex> l(viz_mutex_);
                                          if (s.step == 0) {
                                            viz_->publishGoalImage(goal);
                                            viz_->clearPath();
                                            viz_->publishGoal(s.info.landmark, true);
                                            viz_->track(-1, s.obs.state.pose);
                                            return true;
                                          }
                                          viz_->track(agent_->currentLandmark(), s.obs.state.pose);
                                          if (feedback) feedback(s.info, s.step, s.obs.state.pose);
                                          if (s.step % params_.viz_every == 0) {
                                            viz_->publishPath();
                                            viz_->publishLandmarks(agent_->curiosity(), s.info.phase == agent::Phase::Highway ? s.info.landmark : -1);
                                          }
                                          return true;
                                        });
  if (!r.accepted) return r;
  const agent::GoalTrace& t = r.trace;
  std::lock_guard<std::mutex> l(viz_mutex_);
  viz_->publishPath();
  viz_->publishLandmarks(agent_->curiosity(), -1);
  ++goals_served_;
  goals_reached_ += t.end == agent::GoalEnd::Reached;
  viz_->publishDiagnostics("goals", t.message,
                           {{"goals served", std::to_string(goals_served_)},
                            {"reached (agent's estimate)", std::to_string(goals_reached_)},
                            {"last steps", std::to_string(t.steps)},
                            {"last landmark", std::to_string(t.landmark)},
                            {"last switch step", std::to_string(t.switch_step)},
                            {"last highway arrived", t.highway_arrived ? "yes" : "no"},
                            {"landmarks visited", std::to_string(viz_->landmarksInUse())}});
  return r;
}

bool AgentNode::onService(dr_strategy::ReachGoalImage::Request& req, dr_strategy::ReachGoalImage::Response& res) {
  res.success = false;
  res.landmark = res.switch_step = -1;
  if (!server_) {
    res.message = "train mode: reach_goal_image is served in serve mode (~mode:=serve)";
    return true;
  }
  try {
    agent::ServeResult r = serveGoal(agent::GoalCaller::Service, req.goal, req.max_steps, req.reach_distance,
                                     [] { return !ros::ok(); }, nullptr);
    if (!r.accepted) {
      res.message = r.refusal;
      return true;
    }
    res.success = true;
    copyOutcome(r.trace, res);
  } catch (const std::exception& e) {
    res.success = false;
    res.message = e.what();
    ROS_WARN("dr_strategy: reach_goal_image refused: %s", e.what());
  }
  return true;
}

void AgentNode::onAction(const dr_strategy::ReachGoalImageGoalConstPtr& goal) {
  dr_strategy::ReachGoalImageResult result;
  result.landmark = result.switch_step = -1;
  if (!server_) {
    result.message = "train mode: reach_goal_image is served in serve mode (~mode:=serve)";
    action_->setAborted(result, result.message);
    return;
  }
  try {
    agent::ServeResult r = serveGoal(
        agent::GoalCaller::Action, goal->goal, goal->max_steps, goal->reach_distance,
        [this] { return action_->isPreemptRequested() || !ros::ok(); },
        [this](const agent::ActInfo& inf, int step, const Pose2& pose) {
          dr_strategy::ReachGoalImageFeedback fb;
          fb.phase = agent::phaseName(inf.phase);
          fb.step = step;
          fb.landmark = inf.landmark;
          fb.distance = inf.goal_distance;
          fb.landmark_mse = inf.landmark_mse;
          fb.pose = toPoseMsg(pose);
          action_->publishFeedback(fb);
        });
    if (!r.accepted) {
      result.message = r.refusal;
      action_->setAborted(result, result.message);
      return;
    }
    copyOutcome(r.trace, result);
    if (r.trace.end == agent::GoalEnd::Stopped) action_->setPreempted(result, r.trace.message);
    else action_->setSucceeded(result, r.trace.message);
  } catch (const std::exception& e) {
    result.message = e.what();
    ROS_WARN("dr_strategy: reach_goal_image goal aborted: %s", e.what());
    action_->setAborted(result, result.message);
  }
}

void AgentNode::loadCheckpoint(const std::string& path) {
  try {
    agent_->load(path);
    std::lock_guard<std::mutex> l(viz_mutex_);
    viz_->resetLandmarks(agent_->numLandmarks());
    viz_->publishLandmarkImages(agent_->landmarkImages());
    std_msgs::String m;
    m.data = path + " (" + std::to_string(agent_->updates()) + " updates)";
    loaded_pub_.publish(m);
    ROS_INFO("dr_strategy: reloaded %s", m.data.c_str());
  } catch (const std::exception& e) {
    ROS_ERROR("dr_strategy: checkpoint %s not loaded, keeping the current one: %s", path.c_str(), e.what());
  }
}

void AgentNode::onCheckpoint(const std_msgs::StringConstPtr& msg) {
  if (!server_->announce(msg->data))
    ROS_INFO("dr_strategy: checkpoint %s announced during a goal; loading it before the next goal", msg->data.c_str());
}

agent::TrainOptions AgentNode::trainOptions() const {
  agent::TrainOptions o;
  o.world = params_.world.empty() && env_ ? env_->name() : params_.world;
  o.preset = params_.preset;
  o.kind = params_.kind;
  o.frames = params_.frames;
  o.seed = params_.seed;
  o.out = params_.run;
  o.overrides = params_.overrides;
  o.threads = params_.threads;
  o.final_eval = false;
  return o;
}

int AgentNode::trainLoop() {
  const agent::TrainOptions o = trainOptions();
  agent::TrainHooks hooks;
  hooks.stop = [] { return !ros::ok(); };
  hooks.on_checkpoint = [this](const std::string& path) {
    std_msgs::String m;
    m.data = path;
    checkpoint_pub_.publish(m);
  };
  auto t0 = std::chrono::steady_clock::now();
  auto last_diag = t0;
  std::uint64_t frames_at_diag = 0;
  bool have_frames0 = false, seeded = false;
  agent::HighwayArrivals arrivals;
  agent::Metrics last;
  const std::string world = env_->name();
  hooks.on_step = [&](agent::Agent& ag, const agent::TrainStep& s) {
    if (!have_frames0) {
      frames_at_diag = s.frames;
      have_frames0 = true;
      viz_->resetLandmarks(ag.numLandmarks());
    }
    dr_strategy::Experience e;
    e.header.stamp = ros::Time::now();
    e.header.frame_id = params_.frame_id;
    e.image = toImageMsg(s.obs.image, e.header);
    e.action = s.action;
    e.is_first = s.obs.is_first;
    e.is_last = s.obs.is_last;
    e.pose = toPoseMsg(s.obs.state.pose);
    e.joints = s.obs.state.joints;
    e.frame = s.frames;
    e.world = world;
    experience_pub_.publish(e);
    if (s.update) last = *s.update;
    const agent::ActInfo& inf = ag.info();
    if (s.acting) {
      seeded = true;
      arrivals.observe(inf);
    }
    viz_->track(s.acting ? ag.currentLandmark() : -1, s.obs.state.pose);
    if (s.frames % params_.viz_every == 0) {
      viz_->publishPath();
      viz_->publishLandmarks(ag.curiosity(), seeded && inf.phase == agent::Phase::Highway ? inf.landmark : -1);
    }
    if (seeded && s.frames % params_.images_every == 0) viz_->publishLandmarkImages(ag.landmarkImages());
    auto now = std::chrono::steady_clock::now();
    const double dt = std::chrono::duration<double>(now - last_diag).count();
    if (dt >= 1.0) {
      std::vector<std::pair<std::string, std::string>> kv = {
          {"frames", std::to_string(s.frames)},
          {"frames/s", num((s.frames - frames_at_diag) / dt)},
          {"updates", std::to_string(ag.updates())},
          {"phase", seeded ? agent::phaseName(inf.phase) : "seed (random actions)"},
          {"highway arrivals", std::to_string(arrivals.arrivals) + "/" + std::to_string(arrivals.picks)},
          {"highway arrival rate", arrivals.picks ? num(arrivals.rate()) : "n/a"},
          {"landmarks visited", std::to_string(viz_->landmarksInUse())}};
      for (const char* k : {"wm/loss", "wm/image", "wm/kl", "landmarks/in_use", "highway/return", "explorer/return",
                            "achiever/return", "temporal_distance/loss"})
        if (last.count(k)) kv.push_back({k, num(last[k])});
      viz_->publishDiagnostics("training", seeded ? "learning" : "seed frames", kv);
      last_diag = now;
      frames_at_diag = s.frames;
    }
  };
  for (int i = 0; i < 300 && ros::ok() && static_cast<int>(experience_pub_.getNumSubscribers()) < params_.wait_for_subscribers; ++i)
    ros::Duration(0.1).sleep();
  if (static_cast<int>(experience_pub_.getNumSubscribers()) < params_.wait_for_subscribers)
    ROS_WARN("dr_strategy: %u experience subscribers after 30 s (wanted %d); starting anyway",
             experience_pub_.getNumSubscribers(), params_.wait_for_subscribers);
  const int rc = agent::trainOnEnv(o, *env_, std::cout, hooks);
  ROS_INFO("dr_strategy: training done after %.0f s; checkpoint %s/checkpoint.pt",
           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), params_.run.c_str());
  return rc;
}

int AgentNode::run() {
  if (params_.mode == "serve") {
    ros::waitForShutdown();
    return 0;
  }
  const int rc = trainLoop();
  if (!params_.exit_when_done) ros::waitForShutdown();
  return rc;
}

}  // namespace drs

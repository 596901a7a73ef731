#include "dr_strategy/node/agent_node.hpp"

#include <chrono>
#include <filesystem>
#include <iostream>
#include <sstream>


#include "dr_strategy/Experience.h"
#include "dr_strategy/agent/landmark_poses.hpp"
#include "dr_strategy/agent/train_loop.hpp"
#include "dr_strategy/core/error.hpp"
#include "dr_strategy/core/image.hpp"
#include "dr_strategy/core/stop_signals.hpp"
#include "dr_strategy/node/agent_viz.hpp"
#include "dr_strategy/node/conversions.hpp"
#include "dr_strategy/node/params.hpp"

namespace drs::node {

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

AgentNode::AgentNode(ros::NodeHandle nh, ros::NodeHandle pnh, const AgentNodeParams& params)
    : params_(params), nh_(nh), pnh_(pnh) {
  viz_ = std::make_unique<AgentVizPublishers>(pnh_, params_.frame_id, params_.path_length);
  RosEnvParams ep;
  ep.simulator = params_.simulator;
  if (params_.mode == "serve") {
    std::ostringstream routes;
    agent_ = agent::loadRun(params_.run, params_.threads, params_.overrides, &routes);
    if (!routes.str().empty()) ROS_INFO("dr_strategy: %s", routes.str().c_str());
    ep.image_size = agent_->imageSize();
    env_ = std::make_unique<RosEnv>(nh_, ep);
    if (env_->actionDim() != agent_->actionDim())
      throw core::ConfigError(params_.run, "the run's agent acts in " + std::to_string(agent_->actionDim()) +
                                         " dimensions but simulator world '" + env_->name() + "' takes " +
                                         std::to_string(env_->actionDim()));
    showRun();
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
    // A deep queue: the seed frames come at hundreds per second, and a recorder that stalls for
    // a moment (rosbag opening its file) must not lose them.
    experience_pub_ = nh_.advertise<dr_strategy::Experience>("experience", 2000);
    if (params_.learn) {
      checkpoint_pub_ = nh_.advertise<std_msgs::String>("checkpoint", 1, true);
    } else {
      // An actor: the trainer announces its checkpoints on `checkpoint` (latched: the newest
      // reaches an actor that starts later).
      loaded_pub_ = pnh_.advertise<std_msgs::String>("loaded_checkpoint", 1, true);
      checkpoint_sub_ = nh_.subscribe("checkpoint", 1, &AgentNode::onCheckpoint, this);
    }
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

core::Image AgentNode::goalImage(const sensor_msgs::Image& msg) const {
  try {
    return fromImageMsg(msg, agent_->imageSize());
  } catch (const core::InvalidInput& e) {
    throw core::InvalidInput(std::string("goal image refused: ") + e.what());
  }
}

agent::GoalLimits AgentNode::limits(int max_steps, double reach_distance, bool achiever_only) const {
  agent::GoalLimits l;
  l.max_steps = max_steps > 0 ? max_steps : params_.max_steps;  // 0 (both): the world's
  l.reach_distance = reach_distance == 0 ? params_.reach_distance : reach_distance;
  l.achiever_only = achiever_only;
  return l;
}

agent::ServeResult AgentNode::serveGoal(agent::GoalCaller caller, const sensor_msgs::Image& msg,
                                        const agent::GoalLimits& limits, const std::function<bool()>& stop,
                                        const std::function<void(const agent::ActInfo&, int, const core::Pose2&)>& feedback) {
  const core::Image goal = goalImage(msg);
  agent::ServeResult r = server_->serve(caller, agent::GoalTarget{goal, std::nullopt}, limits, stop,
                                        [&](const agent::GoalStep& s) {
                                          std::lock_guard<std::mutex> l(viz_mutex_);
                                          if (s.step == 0) {
                                            viz_->publishGoalImage(goal);
                                            viz_->tracks.path.clear();
                                            viz_->publishGoal(s.info.landmark, true);
                                            viz_->tracks.track(-1, s.obs.state.pose);
                                            return true;
                                          }
                                          viz_->tracks.track(agent_->currentLandmark(), s.obs.state.pose);
                                          if (feedback) feedback(s.info, s.step, s.obs.state.pose);
                                          if (s.step % params_.viz_every == 0) {
                                            viz_->publishPath();
                                            viz_->publishLandmarks(serve_curiosity_, s.info.phase == agent::Phase::Highway ? s.info.landmark : -1);
                                          }
                                          return true;
                                        });
  if (!r.accepted) return r;
  const agent::GoalTrace& t = r.trace;
  std::lock_guard<std::mutex> l(viz_mutex_);
  viz_->publishPath();
  viz_->publishLandmarks(serve_curiosity_, -1);
  ++goals_served_;
  goals_reached_ += t.end == agent::GoalEnd::Reached;
  viz_->publishDiagnostics("goals", t.message,
                           {{"goals served", std::to_string(goals_served_)},
                            {"reached (agent's estimate)", std::to_string(goals_reached_)},
                            {"last steps", std::to_string(t.steps)},
                            {"last landmark", std::to_string(t.landmark)},
                            {"last switch step", std::to_string(t.switch_step)},
                            {"last highway arrived", t.highway_arrived ? "yes" : "no"},
                            {"landmarks visited", std::to_string(viz_->tracks.inUse())}});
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
    agent::ServeResult r = serveGoal(agent::GoalCaller::Service, req.goal,
                                     limits(req.max_steps, req.reach_distance, req.achiever_only),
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
        agent::GoalCaller::Action, goal->goal, limits(goal->max_steps, goal->reach_distance, goal->achiever_only),
        [this] { return action_->isPreemptRequested() || !ros::ok(); },
        [this](const agent::ActInfo& inf, int step, const core::Pose2& pose) {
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

void AgentNode::showRun() {
  // The landmarks where training placed them (the run's landmark_poses.yaml, if its landmarks
  // are these), coloured by the loaded model's curiosity, as the train view shows them.
  viz_->tracks.reset(agent_->numLandmarks());
  const std::string places = agent::RunDir::landmarkPosesPath(params_.run);
  if (std::filesystem::exists(places)) {
    try {
      const agent::LandmarkPoses p = agent::LandmarkPoses::load(places);
      if (p.size() == agent_->numLandmarks())
        for (int l = 0; l < p.size(); ++l) {
          viz_->tracks.sx[l] = p.mean(l).x * static_cast<double>(p.count(l));
          viz_->tracks.sy[l] = p.mean(l).y * static_cast<double>(p.count(l));
          viz_->tracks.count[l] = p.count(l);
        }
    } catch (const std::exception& e) {
      ROS_WARN("dr_strategy: %s not used: %s", places.c_str(), e.what());
    }
  }
  serve_curiosity_ = agent_->computeCuriosity();
  viz_->publishLandmarks(serve_curiosity_, -1);
  viz_->publishLandmarkImages(agent_->landmarkImages());
}

void AgentNode::loadCheckpoint(const std::string& path) {
  try {
    agent_->load(path);
    std::ostringstream routes;
    agent::buildRunRoutes(*agent_, params_.run, routes);  // agent.route.mode graph: for the new model
    if (!routes.str().empty()) ROS_INFO("dr_strategy: %s", routes.str().c_str());
    std::lock_guard<std::mutex> l(viz_mutex_);
    showRun();
    std_msgs::String m;
    m.data = path + " (" + std::to_string(agent_->updates()) + " updates)";
    loaded_pub_.publish(m);
    ROS_INFO("dr_strategy: reloaded %s", m.data.c_str());
  } catch (const std::exception& e) {
    ROS_ERROR("dr_strategy: checkpoint %s not loaded, keeping the current one: %s", path.c_str(), e.what());
  }
}

void AgentNode::onCheckpoint(const std_msgs::StringConstPtr& msg) {
  if (!server_) {  // an actor: loaded by the training loop at the next episode start
    std::lock_guard<std::mutex> l(pending_mutex_);
    pending_checkpoint_ = msg->data;
    return;
  }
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
  o.learn = params_.learn;
  return o;
}

int AgentNode::trainLoop() {
  const agent::TrainOptions o = trainOptions();
  agent::TrainHooks hooks;
  // SIGINT ends ros::ok(); SIGTERM stops here too: both end with a checkpoint.
  core::StopSignals sigterm({SIGTERM});
  hooks.stop = [] { return !ros::ok() || core::StopSignals::requested(); };
  if (params_.learn) {
    hooks.on_checkpoint = [this](const std::string& path) {
      std_msgs::String m;
      m.data = path;
      checkpoint_pub_.publish(m);
    };
  } else {
    hooks.on_episode_start = [this](agent::Agent& ag) {
      std::string path;
      {
        std::lock_guard<std::mutex> l(pending_mutex_);
        path.swap(pending_checkpoint_);
      }
      if (path.empty()) return;
      try {
        ag.load(path, true);  // its own draws: actors do not explore in lockstep
        std_msgs::String m;
        m.data = path + " (" + std::to_string(ag.updates()) + " updates)";
        loaded_pub_.publish(m);
        ROS_INFO("%s: loaded the learner's checkpoint %s", ros::this_node::getName().c_str(), m.data.c_str());
      } catch (const std::exception& e) {
        ROS_ERROR("dr_strategy: checkpoint %s not loaded, keeping the current model: %s", path.c_str(), e.what());
      }
    };
  }
  auto t0 = std::chrono::steady_clock::now(), last_diag = t0;
  std::uint64_t frames_at_diag = 0;
  bool have_frames0 = false, seeded = false;
  agent::HighwayArrivals arrivals;
  agent::Metrics last;
  const std::string world = env_->name();
  hooks.on_step = [&](agent::Agent& ag, const agent::TrainStep& s) {
    if (!have_frames0) {
      frames_at_diag = s.frames;
      have_frames0 = true;
      viz_->tracks.reset(ag.numLandmarks());
    }
    experience_pub_.publish(toExperienceMsg(s.obs, s.action, s.frames, world, viz_->header()));
    if (s.update) last = *s.update;
    const agent::ActInfo& inf = ag.info();
    if (s.acting) {
      seeded = true;
      arrivals.observe(inf);
    }
    viz_->tracks.track(s.acting ? ag.currentLandmark() : -1, s.obs.state.pose);
    if (s.frames % params_.viz_every == 0) {
      viz_->publishPath();
      viz_->publishLandmarks(ag.curiosity(), seeded && inf.phase == agent::Phase::Highway ? inf.landmark : -1);
    }
    if (seeded && s.frames % params_.images_every == 0) viz_->publishLandmarkImages(ag.landmarkImages());
    auto now = std::chrono::steady_clock::now();
    const double dt = std::chrono::duration<double>(now - last_diag).count();
    if (dt >= 1.0) {
      TrainingStatus st{s.frames, static_cast<std::uint64_t>(ag.updates()), arrivals.arrivals, arrivals.picks,
                        (s.frames - frames_at_diag) / dt, seeded ? agent::phaseName(inf.phase) : "seed (random actions)",
                        viz_->tracks.inUse(), last};
      viz_->publishDiagnostics("training", seeded ? "learning" : "seed frames", AgentViz::trainingValues(st));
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
  // A recorder still holds the last experience messages in its queue: give it time to write
  // them before it is asked to stop.
  if (!params_.shutdown_when_done.empty() && ros::ok()) ros::WallDuration(2.0).sleep();
  shutdownNodes(params_.shutdown_when_done, "training done");
  return rc;
}

}  // namespace drs::node

#include "dr_strategy/node/ros_env.hpp"

#include <cmath>

#include "dr_strategy/EvalGoals.h"
#include "dr_strategy/Observe.h"
#include "dr_strategy/RenderGoal.h"
#include "dr_strategy/Reset.h"
#include "dr_strategy/Step.h"
#include "dr_strategy/core/error.hpp"
#include "dr_strategy/node/conversions.hpp"

namespace drs::node {

struct RosEnv::Clients {
  ros::NodeHandle nh;
  std::string ns;
  ros::ServiceClient step, reset, observe, render;

  std::string name(const std::string& s) const { return ns + "/" + s; }
  void connect() {
    step = nh.serviceClient<dr_strategy::Step>(name("step"), true);
    reset = nh.serviceClient<dr_strategy::Reset>(name("reset"), true);
    observe = nh.serviceClient<dr_strategy::Observe>(name("observe"), true);
    render = nh.serviceClient<dr_strategy::RenderGoal>(name("render_goal"), true);
  }
  // Calls `c`; on failure reconnects once (the simulator may have restarted) and retries.
  template <typename Srv>
  void call(ros::ServiceClient& c, Srv& srv, const char* what) {
    if (c.call(srv)) return;
    if (!ros::service::waitForService(name(what), ros::Duration(5.0)))
      throw core::DataError("simulator service " + name(what) + " is gone");
    connect();
    if (!c.call(srv)) throw core::DataError("call to simulator service " + name(what) + " failed");
  }
};

namespace {
core::Observation fromObsMsg(const dr_strategy::Observation& m, int size) {
  core::Observation o;
  o.image = fromImageMsg(m.image, size);
  o.state.pose = fromPoseMsg(m.pose);
  o.state.joints = m.joints;
  o.is_first = m.is_first;
  o.is_last = m.is_last;
  o.step = m.step;
  return o;
}
}  // namespace

RosEnv::RosEnv(ros::NodeHandle nh, const RosEnvParams& params) : params_(params), clients_(new Clients) {
  std::string ns = params.simulator;
  if (ns.empty() || ns[0] != '/') ns = nh.resolveName(ns);
  clients_->nh = nh;
  clients_->ns = ns;
  for (const char* s : {"step", "reset", "observe", "render_goal", "eval_goals"})
    if (!ros::service::waitForService(clients_->name(s), ros::Duration(params.wait_s)))
      throw core::DataError("simulator service " + clients_->name(s) + " not available after " +
                      std::to_string(static_cast<int>(params.wait_s)) + " s (is the simulator running?)");
  ros::NodeHandle sim(ns);
  int sim_size = 0;
  if (!sim.getParam("world_name", name_) || !sim.getParam("action_dim", action_dim_) ||
      !sim.getParam("episode_length", episode_length_) || !sim.getParam("step_seconds", step_seconds_) ||
      !sim.getParam("image_size", sim_size))
    throw core::DataError(ns + ": simulator params world_name/action_dim/episode_length/step_seconds/image_size missing");
  image_size_ = params.image_size > 0 ? params.image_size : sim_size;
  clients_->connect();
  dr_strategy::EvalGoals eg;
  if (!ros::service::call(clients_->name("eval_goals"), eg)) throw core::DataError(clients_->name("eval_goals") + " failed");
  for (const auto& g : eg.response.goals) {
    core::Goal goal;
    goal.name = g.name;
    goal.state.pose = fromPoseMsg(g.pose);
    goal.state.joints = g.joints;
    goals_.push_back(goal);
    goal_images_.push_back(fromImageMsg(g.image, image_size_));
  }
  step_limit_ = eg.response.step_limit;
  trials_ = eg.response.trials;
  position_l1_ = eg.response.position_l1;
  heading_deg_ = eg.response.heading_deg;
}

RosEnv::~RosEnv() = default;

core::Observation RosEnv::callReset(std::uint64_t seed, double near_radius, int near_goal) {
  dr_strategy::Reset srv;
  srv.request.seed = seed;
  srv.request.near_radius = near_radius;
  srv.request.near_goal = near_goal;
  clients_->call(clients_->reset, srv, "reset");
  if (!srv.response.success)
    throw core::InvalidInput(std::string("simulator refused ") + (near_radius != 0 ? "a near start: " : "reset: ") +
                       srv.response.message);
  core::Observation o = fromObsMsg(srv.response.observation, image_size_);
  state_ = o.state;
  return o;
}

core::Observation RosEnv::reset(std::uint64_t seed) { return callReset(seed, 0.0, 0); }

core::Observation RosEnv::resetNear(const core::Goal& goal, double radius, std::uint64_t seed) {
  for (size_t i = 0; i < goals_.size(); ++i)
    if (goals_[i].name == goal.name) return callReset(seed, radius, static_cast<int>(i));
  throw core::InvalidInput("goal " + goal.name + " is not one of the simulator's goals");
}

core::Observation RosEnv::step(const std::vector<float>& action) {
  core::checkAction(action, action_dim_);
  dr_strategy::Step srv;
  srv.request.action = action;
  clients_->call(clients_->step, srv, "step");
  if (!srv.response.success) throw core::InvalidInput("simulator refused the action: " + srv.response.message);
  core::Observation o = fromObsMsg(srv.response.observation, image_size_);
  state_ = o.state;
  return o;
}

core::Observation RosEnv::observe() {
  dr_strategy::Observe srv;
  clients_->call(clients_->observe, srv, "observe");
  if (!srv.response.success) throw core::DataError("simulator ~observe: " + srv.response.message);
  core::Observation o = fromObsMsg(srv.response.observation, image_size_);
  state_ = o.state;
  return o;
}

core::Image RosEnv::renderState(const core::WorldState& s) {
  dr_strategy::RenderGoal srv;
  srv.request.goal_index = -1;
  srv.request.pose = toPoseMsg(s.pose);
  srv.request.joints = s.joints;
  clients_->call(clients_->render, srv, "render_goal");
  if (!srv.response.success) throw core::InvalidInput("simulator ~render_goal: " + srv.response.message);
  return fromImageMsg(srv.response.image, image_size_);
}

bool RosEnv::success(const core::Goal& goal, const core::WorldState& s) const {
  if (!goal.state.joints.empty() || position_l1_ <= 0) return false;
  return core::poseSuccess(goal.state.pose, s.pose, position_l1_, heading_deg_);
}

}  // namespace drs::node

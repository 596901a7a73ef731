// eval_goals: runs a world's goal set through the dr_strategy node's reach_goal_image action (the
// node runs each goal with agent::reachGoal) and prints the success table. Ground truth comes from
// the simulator's observations (the feedback carries the pose of every step); a trial succeeds at
// the first pose that meets the world's rule (the goal is then cancelled), as `drs eval` stops.
// The table, eval.json and map.png (trajectories coloured by phase, end points by success) are
// core's EvalReport, as drs eval's; goals.png and landmarks.png are written to ~out too.
//
// Params: ~out (dir, default eval), ~trials (0: the world's), ~seed, ~max_steps (0: the world's),
// ~starts ("world", or "near:R": every trial R units from its goal, achiever only, as drs eval),
// ~shutdown_when_done (nodes to end when the table is written or evaluation fails) and
// ~end_launch (then end the launch too: eval.launch ends cleanly),
// ~simulator (namespace, default simulator), ~action (default reach_goal_image), ~world (for the
// map; default the simulator's world_name), ~landmark_images (topic, default
// dr_strategy/landmark_images).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>

#include <actionlib/client/simple_action_client.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>

#include "dr_strategy/EvalGoals.h"
#include "dr_strategy/ReachGoalImageAction.h"
#include "dr_strategy/Reset.h"
#include "dr_strategy/core/eval_report.hpp"
#include "dr_strategy/core/image.hpp"
#include "dr_strategy/node/conversions.hpp"
#include "dr_strategy/node/params.hpp"
#include "dr_strategy/core/env.hpp"
#include "dr_strategy/sim/make_env.hpp"
#include "dr_strategy/sim/map.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "eval_goals");
  ros::NodeHandle nh, pnh("~");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const std::string out = pnh.param<std::string>("out", "eval");
  const std::string sim = pnh.param<std::string>("simulator", "simulator");
  const std::string action = pnh.param<std::string>("action", "reach_goal_image");
  const std::string lm_topic = pnh.param<std::string>("landmark_images", "dr_strategy/landmark_images");
  int trials = pnh.param("trials", 0), seed = pnh.param("seed", 0), max_steps = pnh.param("max_steps", 0);
  try {
    const double near = drs::core::parseStarts(pnh.param<std::string>("starts", "world"));
    const std::string goals_srv = nh.resolveName(sim) + "/eval_goals", reset_srv = nh.resolveName(sim) + "/reset";
    if (!ros::service::waitForService(goals_srv, ros::Duration(60)))
      throw std::runtime_error(goals_srv + " not available after 60 s (is the simulator running?)");
    dr_strategy::EvalGoals eg;
    if (!ros::service::call(goals_srv, eg)) throw std::runtime_error(goals_srv + " failed");
    const auto& R = eg.response;
    if (R.position_l1 <= 0) throw std::runtime_error("the world's success rule is not pose-based (kitchen): use drs eval");
    if (trials <= 0) trials = R.trials;
    if (max_steps <= 0) max_steps = R.step_limit;
    actionlib::SimpleActionClient<dr_strategy::ReachGoalImageAction> ac(nh, action, false);
    if (!ac.waitForServer(ros::Duration(120)))
      throw std::runtime_error("action " + nh.resolveName(action) + " not available after 120 s (is dr_strategy serving?)");
    sensor_msgs::ImageConstPtr lm_img;
    std::mutex lm_mutex;
    auto lm_sub = nh.subscribe<sensor_msgs::Image>(lm_topic, 1, [&](const sensor_msgs::ImageConstPtr& m) {
      std::lock_guard<std::mutex> l(lm_mutex);
      lm_img = m;
    });
    std::string world;
    ros::NodeHandle simnh(nh.resolveName(sim));
    if (!pnh.getParam("world", world) && !simnh.getParam("world", world)) simnh.getParam("world_name", world);
    std::printf("evaluating %zu goals x %d trials, %d steps each, from %s (through %s)\n", R.goals.size(), trials,
                max_steps, near > 0 ? (drs::core::startsText(near) + " starts (achiever only)").c_str() : "the world's start",
                nh.resolveName(action).c_str());
    std::fflush(stdout);
    std::string world_name;
    simnh.getParam("world_name", world_name);
    drs::core::EvalReport report(world_name, drs::core::startsText(near));
    for (size_t gi = 0; gi < R.goals.size() && ros::ok(); ++gi) {
      const auto& g = R.goals[gi];
      const drs::core::Pose2 gp = drs::node::fromPoseMsg(g.pose);
      for (int t = 0; t < trials && ros::ok(); ++t) {
        dr_strategy::Reset rs;
        rs.request.seed = static_cast<std::uint64_t>(seed + t);
        rs.request.near_radius = near;
        rs.request.near_goal = static_cast<int>(gi);
        if (!ros::service::call(reset_srv, rs) || !rs.response.success)
          throw std::runtime_error(reset_srv + " failed: " + rs.response.message);
        // A trial's record lives as long as its feedback callback may run: feedback travels on its
        // own topic and can arrive after the result (the spinner thread then finds it done).
        struct Trial {
          std::mutex m;
          drs::core::TrialRecord tr;
          int success_step = -1;
          bool done = false;
        };
        auto trial = std::make_shared<Trial>();
        trial->tr.states.push_back(drs::core::WorldState{drs::node::fromPoseMsg(rs.response.observation.pose), {}});
        trial->tr.phases.push_back(near > 0 ? drs::core::Phase::Achiever : drs::core::Phase::Highway);
        dr_strategy::ReachGoalImageGoal goal;
        goal.goal = g.image;
        goal.max_steps = max_steps;
        goal.reach_distance = -1;  // run until ground-truth success or the step limit
        goal.achiever_only = near > 0;
        const double l1 = R.position_l1, heading_deg = R.heading_deg;
        ac.sendGoal(goal, {}, {}, [trial, gp, l1, heading_deg, &ac](const dr_strategy::ReachGoalImageFeedbackConstPtr& fb) {
          std::lock_guard<std::mutex> l(trial->m);
          if (trial->done || trial->success_step >= 0) return;
          const drs::core::Pose2 p = drs::node::fromPoseMsg(fb->pose);
          trial->tr.states.push_back(drs::core::WorldState{p, {}});
          trial->tr.phases.push_back(fb->phase == "highway" ? drs::core::Phase::Highway : drs::core::Phase::Achiever);
          if (drs::core::poseSuccess(gp, p, l1, heading_deg)) {
            trial->success_step = fb->step;
            ac.cancelGoal();
          }
        });
        ac.waitForResult(ros::Duration(0));
        const auto state = ac.getState();
        const auto res = ac.getResult();
        std::unique_lock<std::mutex> l(trial->m);
        trial->done = true;
        drs::core::TrialRecord tr = std::move(trial->tr);
        const int success_step = trial->success_step;
        l.unlock();
        if (state == actionlib::SimpleClientGoalState::ABORTED || state == actionlib::SimpleClientGoalState::REJECTED)
          throw std::runtime_error("goal " + g.name + " aborted: " + (res ? res->message : state.getText()));
        tr.success = success_step >= 0;
        tr.steps = tr.success ? success_step : res ? res->steps : static_cast<int>(tr.states.size()) - 1;
        tr.highway_arrived = res && res->highway_arrived;
        tr.switch_step = res ? res->switch_step : -1;
        if (tr.switch_step == 0) tr.phases[0] = drs::core::Phase::Achiever;
        report.add(g.name, gp, tr);
      }
      if (!report.goals().empty()) std::printf("%s", report.goalLine(report.goals().size() - 1).c_str());
      std::fflush(stdout);
    }
    std::printf("%s", report.summaryLine().c_str());
    std::fflush(stdout);

    std::filesystem::create_directories(out);
    report.writeJson(out + "/eval.json");
    try {
      drs::sim::WorldSpec spec = drs::sim::WorldSpec::load(drs::sim::resolveWorldPath(world));
      drs::sim::WorldMap map = drs::sim::renderMap(spec, 1024);
      report.drawTrajectories(map.image, [&](const drs::core::Pose2& p) { return std::make_pair(map.px(p.x), map.py(p.y)); });
      drs::core::savePng(map.image, out + "/map.png");
    } catch (const std::exception& e) {
      ROS_WARN("eval_goals: no map.png for world '%s': %s", world.c_str(), e.what());
    }
    std::vector<drs::core::Image> sheet;
    for (const auto& g : R.goals) sheet.push_back(drs::core::upscaleNearest(drs::node::fromImageMsg(g.image), 2));
    if (!sheet.empty()) drs::core::savePng(drs::core::tile(sheet, 8, 2), out + "/goals.png");
    {
      std::lock_guard<std::mutex> l(lm_mutex);
      if (lm_img) drs::core::savePng(drs::node::fromImageMsg(*lm_img), out + "/landmarks.png");
    }
    std::printf("  wrote %s/{eval.json, map.png, goals.png%s}\n", out.c_str(), lm_img ? ", landmarks.png" : "");
  } catch (const std::exception& e) {
    ROS_FATAL("eval_goals: %s", e.what());
    drs::node::shutdownNodes(drs::node::stringList(pnh, "shutdown_when_done"), std::string("eval_goals failed: ") + e.what());
    if (pnh.param("end_launch", false)) drs::node::endLaunch();
    return 1;
  }
  drs::node::shutdownNodes(drs::node::stringList(pnh, "shutdown_when_done"), "evaluation done");
  if (pnh.param("end_launch", false)) drs::node::endLaunch();
  return 0;
}

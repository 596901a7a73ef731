// save_goals: asks a running simulator for its evaluation goals and writes their images as PNGs.
// Usage: rosrun dr_strategy save_goals _out:=DIR [_service:=/simulator/eval_goals]
#include <filesystem>

#include <ros/ros.h>

#include "dr_strategy/EvalGoals.h"
#include "dr_strategy/core/image.hpp"
#include "dr_strategy/node/conversions.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "save_goals");
  ros::NodeHandle pnh("~");
  const std::string out = pnh.param<std::string>("out", "goals");
  const std::string name = pnh.param<std::string>("service", "/simulator/eval_goals");
  if (!ros::service::waitForService(name, ros::Duration(30))) {
    ROS_FATAL("save_goals: service %s not available after 30 s", name.c_str());
    return 1;
  }
  dr_strategy::EvalGoals srv;
  if (!ros::service::call(name, srv)) {
    ROS_FATAL("save_goals: call to %s failed", name.c_str());
    return 1;
  }
  try {
    std::filesystem::create_directories(out);
    std::vector<drs::core::Image> sheet;
    for (size_t i = 0; i < srv.response.goals.size(); ++i) {
      const auto& g = srv.response.goals[i];
      drs::core::Image img = drs::node::fromImageMsg(g.image);
      char path[512];
      std::snprintf(path, sizeof path, "%s/goal_%02zu_%s.png", out.c_str(), i, g.name.c_str());
      drs::core::savePng(img, path);
      sheet.push_back(drs::core::upscaleNearest(img, 4));
      printf("goal %2zu %-14s x=%7.2f y=%7.2f yaw=%6.1f deg -> %s\n", i, g.name.c_str(), g.pose.x, g.pose.y,
             g.pose.theta * 180.0 / M_PI, path);
    }
    if (!sheet.empty()) drs::core::savePng(drs::core::tile(sheet, 6, 4), out + "/goals.png");
    printf("saved %zu goal images and goals.png to %s (success: L1 < %.2f, heading %s, %d steps, %d trials)\n",
           srv.response.goals.size(), out.c_str(), srv.response.position_l1,
           srv.response.heading_deg > 0 ? (std::to_string(srv.response.heading_deg) + " deg").c_str() : "ignored",
           srv.response.step_limit, srv.response.trials);
  } catch (const std::exception& e) {
    ROS_FATAL("save_goals: %s", e.what());
    return 1;
  }
  return 0;
}

// simulator: serves a world of worlds/ on ROS (see README, "simulator node").
#include <ros/ros.h>

#include "dr_strategy/node/simulator_node.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "simulator");
  ros::NodeHandle nh, pnh("~");
  try {
    drs::node::SimulatorNode node(nh, pnh, drs::node::SimulatorParams::fromParams(pnh));
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("simulator: %s", e.what());
    return 1;
  }
  return 0;
}

// trainer: learns from dr_strategy/Experience bags and/or the live topic (see README, "trainer").
#include <ros/ros.h>

#include "dr_strategy/core/process.hpp"

#include "dr_strategy/node/trainer_node.hpp"

int main(int argc, char** argv) {
  drs::core::preferPassiveOpenMp(argv);  // spinning OpenMP workers starve the simulator and other nodes
  drs::core::keepFreedHeapMemory();  // no page faults from libtorch's per-update allocations
  ros::init(argc, argv, "trainer");
  ros::NodeHandle nh, pnh("~");
  ros::AsyncSpinner spinner(1);
  spinner.start();
  try {
    drs::node::TrainerNode node(nh, pnh, drs::node::TrainerParams::fromParams(pnh));
    const int rc = node.run();
    ros::shutdown();
    return rc;
  } catch (const std::exception& e) {
    ROS_FATAL("trainer: %s", e.what());
    ros::shutdown();
    return 1;
  }
}

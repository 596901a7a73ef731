// dr_strategy: the agent node (serve: reach_goal_image; train: learn against the simulator).
#include <ros/ros.h>

#include "dr_strategy/core/process.hpp"

#include "dr_strategy/node/agent_node.hpp"
#include "dr_strategy/node/params.hpp"

int main(int argc, char** argv) {
  drs::core::preferPassiveOpenMp(argv);  // spinning OpenMP workers starve the simulator and other nodes
  drs::core::keepFreedHeapMemory();  // no page faults from libtorch's per-update allocations
  ros::init(argc, argv, "dr_strategy");
  ros::NodeHandle nh, pnh("~");
  ros::AsyncSpinner spinner(3);  // goals, refusals of concurrent goals, checkpoint announcements
  spinner.start();
  try {
    drs::node::AgentNode node(nh, pnh, drs::node::AgentNodeParams::fromParams(pnh));
    const int rc = node.run();
    if (pnh.param("end_launch", false)) drs::node::endLaunch();  // train.launch: end the launch too
    ros::shutdown();
    return rc;
  } catch (const std::exception& e) {
    ROS_FATAL("dr_strategy: %s", e.what());
    drs::node::shutdownNodes(drs::node::stringList(pnh, "shutdown_when_done"), std::string("dr_strategy failed: ") + e.what());
    if (pnh.param("end_launch", false)) drs::node::endLaunch();
    ros::shutdown();
    return 1;
  }
}

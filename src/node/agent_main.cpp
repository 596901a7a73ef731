// dr_strategy: the agent node (serve: reach_goal_image; train: learn against the simulator).
#include <signal.h>
#include <unistd.h>

#include <fstream>
#include <iterator>
#include <string>

#include <ros/ros.h>

#include "dr_strategy/core/process.hpp"

#include "dr_strategy/node/agent_node.hpp"
#include "dr_strategy/node/params.hpp"

namespace {
// ~end_launch (train.launch): once training is done and the other nodes are shut down, ask the
// roslaunch that started this node to end, as Ctrl-C does. A roslaunch that started its own
// master would otherwise stay up after every node has finished (with a separate roscore it ends
// by itself; then this changes nothing).
void endLaunch() {
  const pid_t parent = getppid();
  std::ifstream f("/proc/" + std::to_string(parent) + "/cmdline");
  const std::string cmd((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (cmd.find("roslaunch") == std::string::npos) return;
  ROS_INFO("dr_strategy: done; ending the launch");
  kill(parent, SIGINT);
}
}  // namespace

int main(int argc, char** argv) {
  drs::preferPassiveOpenMp(argv);  // spinning OpenMP workers starve the simulator and other nodes
  ros::init(argc, argv, "dr_strategy");
  ros::NodeHandle nh, pnh("~");
  ros::AsyncSpinner spinner(3);  // goals, refusals of concurrent goals, checkpoint announcements
  spinner.start();
  try {
    drs::AgentNode node(nh, pnh, drs::AgentNodeParams::fromParams(pnh));
    const int rc = node.run();
    const bool end_launch = pnh.param("end_launch", false);
    if (end_launch) endLaunch();
    ros::shutdown();
    return rc;
  } catch (const std::exception& e) {
    ROS_FATAL("dr_strategy: %s", e.what());
    drs::shutdownNodes(drs::stringList(pnh, "shutdown_when_done"), std::string("dr_strategy failed: ") + e.what());
    if (pnh.param("end_launch", false)) endLaunch();
    ros::shutdown();
    return 1;
  }
}

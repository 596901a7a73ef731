#pragma once
// Helpers every node shares: reading ROS params into plain structs, ending a launch cleanly.
#include <string>
#include <vector>

#include <ros/node_handle.h>

namespace drs::node {

/// The list param `name` of `pnh`: a YAML list of strings, or one string of whitespace-separated
/// words (convenient from launch files); empty if unset.
std::vector<std::string> stringList(const ros::NodeHandle& pnh, const std::string& name);

/// Asks each named node (resolved like a topic) to shut down through its slave API, as `rosnode
/// kill` does; nodes that are not running are skipped. A launch whose work is done ends with
/// every process finishing cleanly instead of roslaunch's "REQUIRED process has died" banner.
void shutdownNodes(const std::vector<std::string>& names, const std::string& reason);

/// Asks the roslaunch that started this process to end, as Ctrl-C does, if it also started the
/// master: such a roslaunch stays up after every node has finished. With a separate roscore it
/// ends by itself, and this does nothing. For ~end_launch.
void endLaunch();

}  // namespace drs::node

#pragma once
// Helpers for reading ROS params into the nodes' plain parameter structs.
#include <string>
#include <vector>

#include <ros/node_handle.h>

namespace drs {

/// The list param `name` of `pnh`: a YAML list of strings, or one string of whitespace-separated
/// words (convenient from launch files); empty if unset.
std::vector<std::string> stringList(const ros::NodeHandle& pnh, const std::string& name);

}  // namespace drs

// What every node shares: list params, and ending the other nodes of a launch and the launch.
#include "dr_strategy/node/params.hpp"

#include <signal.h>
#include <unistd.h>

#include <fstream>
#include <iterator>

#include <ros/master.h>
#include <ros/network.h>
#include <ros/ros.h>
#include <xmlrpcpp/XmlRpcClient.h>

namespace drs {

std::vector<std::string> stringList(const ros::NodeHandle& pnh, const std::string& name) {
  std::vector<std::string> out;
  if (pnh.getParam(name, out)) return out;
  std::string s, cur;
  if (!pnh.getParam(name, s)) return out;
  for (char c : s + " ")
    if (c == ' ' || c == '\n' || c == '\t') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  return out;
}

void shutdownNodes(const std::vector<std::string>& names, const std::string& reason) {
  for (const std::string& name : names) {
    const std::string resolved = ros::names::resolve(name);
    XmlRpc::XmlRpcValue args, result, payload;
    args[0] = ros::this_node::getName();
    args[1] = resolved;
    if (!ros::master::execute("lookupNode", args, result, payload, false)) continue;
    std::string host;
    std::uint32_t port = 0;
    if (!ros::network::splitURI(static_cast<std::string>(payload), host, port)) continue;
    XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
    XmlRpc::XmlRpcValue call, reply;
    call[0] = ros::this_node::getName();
    call[1] = reason;
    if (client.execute("shutdown", call, reply))
      ROS_INFO("%s: asked %s to shut down (%s)", ros::this_node::getName().c_str(), resolved.c_str(), reason.c_str());
    client.close();
  }
}

void endLaunch() {
  const pid_t parent = getppid();
  std::ifstream f("/proc/" + std::to_string(parent) + "/cmdline");
  const std::string cmd((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (cmd.find("roslaunch") == std::string::npos) return;
  ROS_INFO("%s: done; ending the launch", ros::this_node::getName().c_str());
  kill(parent, SIGINT);
}

}  // namespace drs

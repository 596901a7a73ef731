// What every node shares: list params, and ending the other nodes of a launch and the launch.
#include "dr_strategy/node/params.hpp"

#include <signal.h>
#include <unistd.h>

#include <fstream>
#include <iterator>
#include <sstream>

#include <ros/master.h>
#include <ros/network.h>
#include <ros/ros.h>
#include <xmlrpcpp/XmlRpcClient.h>

namespace drs::node {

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

namespace {
// The parent process of `pid` (0 if unknown, e.g. not on this machine).
pid_t parentOf(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const auto close = stat.rfind(')');  // "pid (comm) state ppid ..."
  if (close == std::string::npos) return 0;
  std::istringstream rest(stat.substr(close + 1));
  std::string state;
  long ppid = 0;
  rest >> state >> ppid;
  return static_cast<pid_t>(ppid);
}
}  // namespace

void endLaunch() {
  const pid_t parent = getppid();
  std::ifstream f("/proc/" + std::to_string(parent) + "/cmdline");
  const std::string cmd((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (cmd.find("roslaunch") == std::string::npos) return;
  // Only a roslaunch that started the master itself stays up; with a separate roscore it ends
  // by itself once every node has finished (and the nodes it was asked to end finish writing).
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  if (!ros::master::execute("getPid", args, result, payload, false)) return;
  if (parentOf(static_cast<pid_t>(static_cast<int>(payload))) != parent) return;
  // Give the nodes asked to shut down a moment to finish (a recorder closing its bag).
  ros::WallDuration(1.0).sleep();
  ROS_INFO("%s: done; ending the launch", ros::this_node::getName().c_str());
  kill(parent, SIGINT);
}

}  // namespace drs::node

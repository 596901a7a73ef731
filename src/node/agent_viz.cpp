#include "dr_strategy/node/agent_viz.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "dr_strategy/core/image.hpp"
#include "dr_strategy/node/conversions.hpp"

namespace drs::node {

void LandmarkTracks::reset(int landmarks) {
  sx.assign(landmarks, 0.0);
  sy.assign(landmarks, 0.0);
  count.assign(landmarks, 0);
}

void LandmarkTracks::track(int landmark, const core::Pose2& p) {
  if (landmark >= 0 && landmark < static_cast<int>(count.size())) {
    sx[landmark] += p.x;
    sy[landmark] += p.y;
    ++count[landmark];
  }
  path.push_back(p);
  while (path.size() > path_length) path.pop_front();
}

int LandmarkTracks::inUse() const {
  return static_cast<int>(std::count_if(count.begin(), count.end(), [](auto c) { return c > 0; }));
}

nav_msgs::Path AgentViz::path(const LandmarkTracks& t, const std_msgs::Header& h) {
  nav_msgs::Path m;
  m.header = h;
  for (const core::Pose2& p : t.path) {
    geometry_msgs::PoseStamped ps;
    ps.header.frame_id = h.frame_id;
    ps.pose.position.x = p.x;
    ps.pose.position.y = p.y;
    ps.pose.position.z = 0.05;
    ps.pose.orientation.z = std::sin(p.yaw / 2);
    ps.pose.orientation.w = std::cos(p.yaw / 2);
    m.poses.push_back(ps);
  }
  return m;
}

std_msgs::ColorRGBA AgentViz::heat(double v, double alpha) {
  std_msgs::ColorRGBA c;
  v = std::clamp(v, 0.0, 1.0);
  c.r = static_cast<float>(std::clamp(2 * v - 0.5, 0.0, 1.0));
  c.g = static_cast<float>(1.0 - std::abs(2 * v - 1.0));
  c.b = static_cast<float>(std::clamp(1.5 - 2 * v, 0.0, 1.0));
  c.a = static_cast<float>(alpha);
  return c;
}

namespace {
visualization_msgs::MarkerArray cleared() {
  visualization_msgs::MarkerArray arr;
  visualization_msgs::Marker clear;
  clear.action = visualization_msgs::Marker::DELETEALL;
  arr.markers.push_back(clear);
  return arr;
}
}  // namespace

visualization_msgs::MarkerArray AgentViz::landmarks(const LandmarkTracks& t, const std::vector<double>& curiosity,
                                                    int target, const std_msgs::Header& h) {
  visualization_msgs::MarkerArray arr = cleared();
  const double cmax = curiosity.empty() ? 0 : *std::max_element(curiosity.begin(), curiosity.end());
  std::uint64_t total = 0;
  for (auto c : t.count) total += c;
  for (size_t l = 0; l < t.count.size(); ++l) {
    if (!t.count[l]) continue;
    visualization_msgs::Marker m;
    m.header = h;
    m.ns = "landmarks";
    m.id = static_cast<int>(l);
    m.type = visualization_msgs::Marker::SPHERE;
    m.pose.position.x = t.sx[l] / t.count[l];
    m.pose.position.y = t.sy[l] / t.count[l];
    m.pose.position.z = 0.5;
    m.pose.orientation.w = 1;
    const double share = static_cast<double>(t.count[l]) / std::max<std::uint64_t>(1, total);
    m.scale.x = m.scale.y = m.scale.z = 0.4 + 2.0 * std::sqrt(share);
    if (cmax > 0 && l < curiosity.size()) m.color = heat(curiosity[l] / cmax);
    else m.color.r = m.color.g = m.color.b = 0.7f, m.color.a = 0.9f;
    arr.markers.push_back(m);
    visualization_msgs::Marker label = m;
    label.ns = "landmark_labels";
    label.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    label.text = std::to_string(l);
    label.pose.position.z = 1.6;
    label.scale.x = label.scale.y = 0;
    label.scale.z = 0.6;
    label.color.r = label.color.g = label.color.b = label.color.a = 1.0f;
    arr.markers.push_back(label);
    if (static_cast<int>(l) == target) {
      visualization_msgs::Marker ring = m;
      ring.ns = "highway_target";
      ring.id = 0;
      ring.type = visualization_msgs::Marker::CYLINDER;
      ring.scale.x = ring.scale.y = m.scale.x + 0.6;
      ring.scale.z = 0.05;
      ring.pose.position.z = 0.1;
      ring.color.r = ring.color.g = ring.color.b = 1.0f;
      ring.color.a = 0.8f;
      arr.markers.push_back(ring);
    }
  }
  return arr;
}

visualization_msgs::MarkerArray AgentViz::goal(const LandmarkTracks& t, int landmark, bool active,
                                               const std_msgs::Header& h) {
  visualization_msgs::MarkerArray arr = cleared();
  if (!active || landmark < 0 || landmark >= static_cast<int>(t.count.size()) || !t.count[landmark]) return arr;
  visualization_msgs::Marker m;
  m.header = h;
  m.ns = "goal";
  m.type = visualization_msgs::Marker::CYLINDER;
  m.pose.position.x = t.sx[landmark] / t.count[landmark];
  m.pose.position.y = t.sy[landmark] / t.count[landmark];
  // Wider than a small landmark and taller than any (their tops stay below 1.7), so that the
  // top-down view shows it above the goal landmark's sphere.
  m.pose.position.z = 1.5;
  m.pose.orientation.w = 1;
  m.scale.x = m.scale.y = 1.0;
  m.scale.z = 3.0;
  m.color.g = 1.0f;
  m.color.a = 0.7f;
  arr.markers.push_back(m);
  visualization_msgs::Marker label = m;
  label.ns = "goal_label";
  label.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
  label.text = "goal (landmark " + std::to_string(landmark) + ")";
  label.pose.position.y += 1.2;  // beside the column, not over it
  label.pose.position.z = 3.5;
  label.scale.z = 0.6;
  label.color.r = label.color.b = 1.0f;
  arr.markers.push_back(label);
  return arr;
}

sensor_msgs::Image AgentViz::landmarkImages(std::vector<core::Image> images, const std_msgs::Header& h) {
  for (auto& im : images) im = core::upscaleNearest(im, std::max(1, 64 / std::max(1, im.width)));
  return toImageMsg(core::tile(images, 8, 2), h);
}

sensor_msgs::Image AgentViz::goalImage(const core::Image& image, const std_msgs::Header& h) {
  return toImageMsg(core::upscaleNearest(image, std::max(1, 128 / std::max(1, image.width))), h);
}

diagnostic_msgs::DiagnosticArray AgentViz::diagnostics(const std::string& node, const std::string& name,
                                                       const std::string& message,
                                                       const std::vector<std::pair<std::string, std::string>>& kv,
                                                       const ros::Time& stamp) {
  diagnostic_msgs::DiagnosticArray arr;
  arr.header.stamp = stamp;
  diagnostic_msgs::DiagnosticStatus s;
  s.level = diagnostic_msgs::DiagnosticStatus::OK;
  s.name = node + ": " + name;
  s.message = message;
  s.hardware_id = "dr_strategy";
  for (const auto& [k, v] : kv) {
    diagnostic_msgs::KeyValue x;
    x.key = k;
    x.value = v;
    s.values.push_back(x);
  }
  arr.status.push_back(s);
  return arr;
}

namespace {
std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}
}  // namespace

std::vector<std::pair<std::string, std::string>> AgentViz::trainingValues(const TrainingStatus& s) {
  std::vector<std::pair<std::string, std::string>> kv = {
      {"frames", std::to_string(s.frames)},
      {"frames/s", num(s.frames_per_s)},
      {"updates", std::to_string(s.updates)},
      {"phase", s.phase},
      {"highway arrivals", std::to_string(s.arrivals) + "/" + std::to_string(s.picks)},
      {"highway arrival rate", s.picks ? num(static_cast<double>(s.arrivals) / s.picks) : "n/a"},
      {"landmarks visited", std::to_string(s.landmarks_visited)}};
  for (const char* k : {"wm/loss", "wm/image", "wm/kl", "landmarks/in_use", "highway/return", "explorer/return",
                        "achiever/return", "temporal_distance/loss"})
    if (auto it = s.metrics.find(k); it != s.metrics.end()) kv.push_back({k, num(it->second)});
  return kv;
}

AgentVizPublishers::AgentVizPublishers(ros::NodeHandle& pnh, const std::string& frame, int path_length)
    : frame_(frame), node_name_(ros::this_node::getName()) {
  ros::NodeHandle nh;
  tracks.path_length = static_cast<size_t>(path_length);
  landmarks_ = pnh.advertise<visualization_msgs::MarkerArray>("landmarks", 1, true);
  path_ = pnh.advertise<nav_msgs::Path>("trajectory", 1, true);
  goal_ = pnh.advertise<visualization_msgs::MarkerArray>("goal", 1, true);
  lm_images_ = pnh.advertise<sensor_msgs::Image>("landmark_images", 1, true);
  goal_image_ = pnh.advertise<sensor_msgs::Image>("goal_image", 1, true);
  diagnostics_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
}

std_msgs::Header AgentVizPublishers::header(bool with_frame) const {
  std_msgs::Header h;
  h.stamp = ros::Time::now();
  if (with_frame) h.frame_id = frame_;
  return h;
}

void AgentVizPublishers::publishPath() { path_.publish(AgentViz::path(tracks, header())); }

void AgentVizPublishers::publishLandmarks(const std::vector<double>& curiosity, int target) {
  landmarks_.publish(AgentViz::landmarks(tracks, curiosity, target, header()));
}

void AgentVizPublishers::publishGoal(int landmark, bool active) {
  goal_.publish(AgentViz::goal(tracks, landmark, active, header()));
}

void AgentVizPublishers::publishLandmarkImages(std::vector<core::Image> images) {
  if (!images.empty()) lm_images_.publish(AgentViz::landmarkImages(std::move(images), header()));
}

void AgentVizPublishers::publishGoalImage(const core::Image& image) {
  goal_image_.publish(AgentViz::goalImage(image, header(false)));
}

void AgentVizPublishers::publishDiagnostics(const std::string& name, const std::string& message,
                                            const std::vector<std::pair<std::string, std::string>>& kv) {
  diagnostics_.publish(AgentViz::diagnostics(node_name_, name, message, kv, ros::Time::now()));
}

}  // namespace drs::node

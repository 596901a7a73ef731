#include "dr_strategy/node/conversions.hpp"

#include "dr_strategy/core/error.hpp"
#include "dr_strategy/core/image.hpp"

namespace drs {

sensor_msgs::Image toImageMsg(const Image& img, const std_msgs::Header& header) {
  sensor_msgs::Image m;
  m.header = header;
  m.width = img.width;
  m.height = img.height;
  m.encoding = "rgb8";
  m.is_bigendian = 0;
  m.step = img.width * 3;
  m.data = img.data;
  return m;
}

Image fromImageMsg(const sensor_msgs::Image& m, int size) {
  if (m.width == 0 || m.height == 0 || m.data.empty())
    throw InvalidInput("image is empty (" + std::to_string(m.width) + "x" + std::to_string(m.height) + ")");
  int channels = 0, r = 0, g = 1, b = 2;
  if (m.encoding == "rgb8") channels = 3;
  else if (m.encoding == "bgr8") { channels = 3; r = 2; b = 0; }
  else if (m.encoding == "rgba8") channels = 4;
  else if (m.encoding == "bgra8") { channels = 4; r = 2; b = 0; }
  else if (m.encoding == "mono8") { channels = 1; r = g = b = 0; }
  else
    throw InvalidInput("image encoding '" + m.encoding + "' is not supported (use rgb8, bgr8, rgba8, bgra8 or mono8)");
  if (m.step < m.width * channels || m.data.size() < static_cast<size_t>(m.step) * m.height)
    throw InvalidInput("image data (" + std::to_string(m.data.size()) + " bytes, step " +
                       std::to_string(m.step) + ") does not match " + std::to_string(m.width) + "x" +
                       std::to_string(m.height) + " " + m.encoding);
  Image img(m.width, m.height);
  for (unsigned y = 0; y < m.height; ++y) {
    const std::uint8_t* row = m.data.data() + static_cast<size_t>(y) * m.step;
    for (unsigned x = 0; x < m.width; ++x) {
      const std::uint8_t* s = row + x * channels;
      std::uint8_t* d = img.at(x, y);
      d[0] = s[r];
      d[1] = s[g];
      d[2] = s[b];
    }
  }
  return size > 0 ? resize(img, size, size) : img;
}

geometry_msgs::Pose2D toPoseMsg(const Pose2& p) {
  geometry_msgs::Pose2D m;
  m.x = p.x;
  m.y = p.y;
  m.theta = p.yaw;
  return m;
}

Pose2 fromPoseMsg(const geometry_msgs::Pose2D& m) { return Pose2{m.x, m.y, m.theta}; }

dr_strategy::Observation toObservationMsg(const Observation& o, const std_msgs::Header& header) {
  dr_strategy::Observation m;
  m.image = toImageMsg(o.image, header);
  m.pose = toPoseMsg(o.state.pose);
  m.joints = o.state.joints;
  m.is_first = o.is_first;
  m.is_last = o.is_last;
  m.step = o.step;
  return m;
}

dr_strategy::Experience toExperienceMsg(const Observation& o, const std::vector<float>& action, std::uint64_t frame,
                                        const std::string& world, const std_msgs::Header& header) {
  dr_strategy::Experience e;
  e.header = header;
  e.image = toImageMsg(o.image, header);
  e.action = action;
  e.is_first = o.is_first;
  e.is_last = o.is_last;
  e.pose = toPoseMsg(o.state.pose);
  e.joints = o.state.joints;
  e.frame = frame;
  e.world = world;
  return e;
}

}  // namespace drs

#include "dr_strategy/node/conversions.hpp"

#include "dr_strategy/core/error.hpp"
#include "dr_strategy/core/image.hpp"

namespace drs::node {

sensor_msgs::Image toImageMsg(const core::Image& img, const std_msgs::Header& header) {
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

core::Image fromImageMsg(const sensor_msgs::Image& m, int size) {
  if (m.width == 0 || m.height == 0 || m.data.empty())
    throw core::InvalidInput("image is empty (" + std::to_string(m.width) + "x" + std::to_string(m.height) + ")");
  int channels = 0, r = 0, g = 1, b = 2;
  if (m.encoding == "rgb8") channels = 3;
  else if (m.encoding == "bgr8") { channels = 3; r = 2; b = 0; }
  else if (m.encoding == "rgba8") channels = 4;
  else if (m.encoding == "bgra8") { channels = 4; r = 2; b = 0; }
  else if (m.encoding == "mono8") { channels = 1; r = g = b = 0; }
  else
    throw core::InvalidInput("image encoding '" + m.encoding + "' is not supported (use rgb8, bgr8, rgba8, bgra8 or mono8)");
  // Every size in 64 bits: width, height and step are 32-bit fields whose products wrap round.
  const std::uint64_t w = m.width, h = m.height, step = m.step, row = w * static_cast<std::uint64_t>(channels);
  if (w * h > kMaxImagePixels)
    throw core::InvalidInput("image of " + std::to_string(m.width) + "x" + std::to_string(m.height) + " pixels is above the " +
                       std::to_string(kMaxImagePixels) + "-pixel limit");
  // ROS rows may be padded (step > width x channels); the data is exactly step x height bytes.
  if (step < row || m.data.size() != step * h)
    throw core::InvalidInput("image data (" + std::to_string(m.data.size()) + " bytes, step " + std::to_string(m.step) +
                       ") does not match " + std::to_string(m.width) + "x" + std::to_string(m.height) + " " +
                       m.encoding + " (expected step >= " + std::to_string(row) + " and step x height bytes)");
  core::Image img(static_cast<int>(w), static_cast<int>(h));
  for (std::uint64_t y = 0; y < h; ++y) {
    const std::uint8_t* src = m.data.data() + y * step;
    for (std::uint64_t x = 0; x < w; ++x) {
      const std::uint8_t* s = src + x * channels;
      std::uint8_t* d = img.at(static_cast<int>(x), static_cast<int>(y));
      d[0] = s[r];
      d[1] = s[g];
      d[2] = s[b];
    }
  }
  return size > 0 ? core::resize(img, size, size) : img;
}

geometry_msgs::Pose2D toPoseMsg(const core::Pose2& p) {
  geometry_msgs::Pose2D m;
  m.x = p.x;
  m.y = p.y;
  m.theta = p.yaw;
  return m;
}

core::Pose2 fromPoseMsg(const geometry_msgs::Pose2D& m) { return core::Pose2{m.x, m.y, m.theta}; }

dr_strategy::Observation toObservationMsg(const core::Observation& o, const std_msgs::Header& header) {
  dr_strategy::Observation m;
  m.image = toImageMsg(o.image, header);
  m.pose = toPoseMsg(o.state.pose);
  m.joints = o.state.joints;
  m.is_first = o.is_first;
  m.is_last = o.is_last;
  m.step = o.step;
  return m;
}

dr_strategy::Experience toExperienceMsg(const core::Observation& o, const std::vector<float>& action, std::uint64_t frame,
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

}  // namespace drs::node

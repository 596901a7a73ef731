#pragma once
// Conversions between ROS messages and the ROS-free core types.
#include <cstdint>

#include <geometry_msgs/Pose2D.h>
#include <sensor_msgs/Image.h>
#include <std_msgs/Header.h>

#include "dr_strategy/Experience.h"
#include "dr_strategy/Observation.h"
#include "dr_strategy/core/types.hpp"

namespace drs::node {

/// Largest image (width x height) fromImageMsg accepts: 4096 x 4096. Larger ones are refused
/// before anything is allocated.
constexpr std::uint64_t kMaxImagePixels = 4096ull * 4096ull;

/// An rgb8 sensor_msgs/Image of `img` with `header`.
sensor_msgs::Image toImageMsg(const core::Image& img, const std_msgs::Header& header);
/// Converts an rgb8, bgr8, rgba8, bgra8 or mono8 image message to rgb8 and resizes it to
/// size x size (size <= 0 keeps the size). Rows may be padded (step >= width x channels, as
/// ROS allows); the data must be exactly step x height bytes. Throws InvalidInput for an empty
/// image, another encoding, more than kMaxImagePixels pixels, a step below a row, or a data
/// length other than step x height.
core::Image fromImageMsg(const sensor_msgs::Image& msg, int size = 0);
/// Pose2D of a Pose2.
geometry_msgs::Pose2D toPoseMsg(const core::Pose2& p);
/// Pose2 of a Pose2D.
core::Pose2 fromPoseMsg(const geometry_msgs::Pose2D& p);
/// The Observation message of an observation (image stamped with `header`).
dr_strategy::Observation toObservationMsg(const core::Observation& o, const std_msgs::Header& header);
/// The Experience message of a training step: `o`, the `action` that led to it, the run's
/// `frame` count and `world` name (image stamped with `header`).
dr_strategy::Experience toExperienceMsg(const core::Observation& o, const std::vector<float>& action, std::uint64_t frame,
                                        const std::string& world, const std_msgs::Header& header);

}  // namespace drs::node

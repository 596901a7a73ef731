#pragma once
// Helpers for the learn tests: presets from the source tree and a tiny synthetic world.
#include <cstdlib>
#include <random>
#include <string>

#include "dr_strategy/core/replay.hpp"
#include "dr_strategy/learn/config.hpp"

namespace drs::test {

/// Path of config/<name>.yaml in the source tree (DRS_SOURCE_DIR is set by ctest).
inline std::string presetPath(const std::string& name) {
  const char* src = std::getenv("DRS_SOURCE_DIR");
  return std::string(src ? src : DRS_TEST_SOURCE_DIR) + "/config/" + name + ".yaml";
}

/// The tiny preset with action_dim 2 and `overrides`.
inline learn::RunConfig tinyConfig(const std::vector<std::string>& overrides = {}) {
  auto c = learn::loadRunConfig(presetPath("tiny"), overrides);
  c.world_model.action_dim = 2;
  return c;
}

/// A replay config of `image_size` frames and two-float actions; `state_dim` floats of ground
/// truth per step (0: none).
inline core::ReplayConfig replayConfig(int image_size, std::uint64_t capacity, std::uint64_t chunk = 1000, int state_dim = 0) {
  core::ReplayConfig rc;
  rc.image_size = image_size;
  rc.action_dim = 2;
  rc.capacity = capacity;
  rc.chunk = chunk;
  rc.state_dim = state_dim;
  return rc;
}

/// A 16x16 world: a bright 3x3 square on a dark gradient, moved by round(1.5 * action) pixels
/// per step (clamped to the frame). Random-walk actions, held for 3 steps. With state_dim >= 3
/// the square's pixel position is kept as the ground truth (x, y, yaw 0).
inline void fillSpriteWorld(core::ReplayBuffer& rb, int steps, std::uint64_t seed) {
  const int S = rb.config().image_size;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  int x = S / 2, y = S / 2;
  std::vector<float> a(2, 0.f), zero(2, 0.f);
  for (int t = 0; t < steps; ++t) {
    const bool first = t % 200 == 0;
    if (!first) {
      if (t % 3 == 0) {
        a[0] = u(rng);
        a[1] = u(rng);
      }
      x = std::clamp(x + static_cast<int>(std::lround(1.5f * a[0])), 1, S - 2);
      y = std::clamp(y + static_cast<int>(std::lround(1.5f * a[1])), 1, S - 2);
    }
    core::Image im(S, S);
    for (int r = 0; r < S; ++r)
      for (int c = 0; c < S; ++c) {
        auto* p = im.at(c, r);
        p[0] = static_cast<std::uint8_t>(20 + 4 * c);
        p[1] = static_cast<std::uint8_t>(20 + 4 * r);
        p[2] = 40;
        if (std::abs(c - x) <= 1 && std::abs(r - y) <= 1) {
          p[0] = 250;
          p[1] = 220;
          p[2] = 30;
        }
      }
    rb.add(im, first ? zero : a, first, false,
           {static_cast<float>(x), static_cast<float>(y), 0.f});
  }
}

}  // namespace drs::test

// drs replay (src/tools/cmd_replay.cpp): what it reports of a replay directory's motion.
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <sstream>
#include <vector>

#include "commands.hpp"
#include "dr_strategy/core/replay.hpp"

namespace fs = std::filesystem;

TEST(CmdReplay, ReportsTheShareOfStepsThatDidNotMove) {
  // 40 steps of one stream: the agent moves 0.5 units on every even step and stands still (a
  // move into a wall) on every odd one; the first step is an episode start.
  const fs::path dir = fs::temp_directory_path() / ("drs_cmd_replay_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  drs::ReplayConfig c;
  c.capacity = 100;
  c.chunk = 10;
  c.image_size = 4;
  c.state_dim = 3;
  {
    drs::ReplayBuffer rb(c);
    rb.setSaveDir(dir.string());
    std::vector<std::uint8_t> frame(4 * 4 * 3, 0);
    const float action[2] = {0.f, 0.f};
    float x = 2.5f;
    for (int g = 0; g < 40; ++g) {
      if (g > 0 && g % 2 == 0) x += 0.5f;
      const float state[3] = {x, 2.5f, 0.f};
      rb.add(frame.data(), action, g == 0, false, state);
    }
  }
  std::ostringstream out;
  auto* old = std::cout.rdbuf(out.rdbuf());
  const int rc = drs::cmdReplay({"--data", dir.string(), "--length", "8", "--samples", "400"});
  std::cout.rdbuf(old);
  fs::remove_all(dir);
  ASSERT_EQ(rc, 0) << out.str();
  const std::string s = out.str();
  const auto at = s.find("still=");
  ASSERT_NE(at, std::string::npos) << s;
  const double still = std::stod(s.substr(at + 6));
  EXPECT_NEAR(still, 0.5, 0.08) << s;  // 3 or 4 of the 7 steps of each sampled sequence
  EXPECT_NE(s.find("max_move=0.5"), std::string::npos) << s;
}

TEST(CmdReplay, WithAWorldCountsTheStepsPerRoomAndDrawsThem) {
  // 30 steps in four_rooms' room 0 (x < 15, y < 15), then 10 in room 1 (x > 15).
  const fs::path dir = fs::temp_directory_path() / ("drs_cmd_replay_rooms_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  drs::ReplayConfig c;
  c.capacity = 100;
  c.chunk = 10;
  c.image_size = 4;
  c.state_dim = 3;
  {
    drs::ReplayBuffer rb(c);
    rb.setSaveDir(dir.string());
    std::vector<std::uint8_t> frame(4 * 4 * 3, 0);
    const float action[2] = {0.f, 0.f};
    for (int g = 0; g < 40; ++g) {
      const float state[3] = {g < 30 ? 2.5f + 0.1f * g : 17.0f, 2.5f, 0.f};
      rb.add(frame.data(), action, g == 0, false, state);
    }
  }
  std::ostringstream out;
  auto* old = std::cout.rdbuf(out.rdbuf());
  const int rc = drs::cmdReplay({"--data", dir.string(), "--samples", "10", "--world", "four_rooms"});
  std::cout.rdbuf(old);
  const bool png = fs::exists(dir / "visited.png");
  fs::remove_all(dir);
  ASSERT_EQ(rc, 0) << out.str();
  EXPECT_NE(out.str().find("steps per room: 0:30 1:10 2:0 3:0 (2 of 4 rooms reached)"), std::string::npos) << out.str();
  EXPECT_TRUE(png);
}

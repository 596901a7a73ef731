// drs replay (src/tools/cmd_replay.cpp): what it reports of a replay directory's motion.
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <sstream>
#include <vector>

#include "commands.hpp"
#include "dr_strategy/core/replay.hpp"

namespace fs = std::filesystem;

namespace {
// A replay directory of one stream whose step g is at (xs[g], 2.5); the first step starts an episode.
fs::path writeReplay(const std::string& name, const std::vector<float>& xs) {
  const fs::path dir = fs::temp_directory_path() / (name + std::to_string(::getpid()));
  fs::remove_all(dir);
  drs::core::ReplayConfig c;
  c.capacity = 100;
  c.chunk = 10;
  c.image_size = 4;
  c.state_dim = 3;
  drs::core::ReplayBuffer rb(c);
  rb.setSaveDir(dir.string());
  std::vector<std::uint8_t> frame(4 * 4 * 3, 0);
  const float action[2] = {0.f, 0.f};
  for (std::size_t g = 0; g < xs.size(); ++g) {
    const float state[3] = {xs[g], 2.5f, 0.f};
    rb.add(frame.data(), action, g == 0, false, state);
  }
  return dir;
}

// drs replay's output for `args` after --data DIR, and its exit code.
std::pair<int, std::string> runReplay(const fs::path& dir, std::vector<std::string> args) {
  args.insert(args.begin(), {"--data", dir.string()});
  std::ostringstream out;
  auto* old = std::cout.rdbuf(out.rdbuf());
  const int rc = drs::tool::cmdReplay(args);
  std::cout.rdbuf(old);
  return {rc, out.str()};
}
}  // namespace

TEST(CmdReplay, ReportsTheShareOfStepsThatDidNotMove) {
  // 40 steps: the agent moves 0.5 units on every even step and stands still (a move into a
  // wall) on every odd one.
  std::vector<float> xs;
  float x = 2.5f;
  for (int g = 0; g < 40; ++g) xs.push_back(x += (g > 0 && g % 2 == 0) ? 0.5f : 0.0f);
  const fs::path dir = writeReplay("drs_cmd_replay_", xs);
  const auto [rc, s] = runReplay(dir, {"--length", "8", "--samples", "400"});
  fs::remove_all(dir);
  ASSERT_EQ(rc, 0) << s;
  const auto at = s.find("still=");
  ASSERT_NE(at, std::string::npos) << s;
  const double still = std::stod(s.substr(at + 6));
  EXPECT_NEAR(still, 0.5, 0.08) << s;  // 3 or 4 of the 7 steps of each sampled sequence
  EXPECT_NE(s.find("max_move=0.5"), std::string::npos) << s;
}

TEST(CmdReplay, WithAWorldCountsTheStepsPerRoomAndDrawsThem) {
  // 30 steps in four_rooms' room 0 (x < 15, y < 15), then 10 in room 1 (x > 15).
  std::vector<float> xs;
  for (int g = 0; g < 40; ++g) xs.push_back(g < 30 ? 2.5f + 0.1f * g : 17.0f);
  const fs::path dir = writeReplay("drs_cmd_replay_rooms_", xs);
  const auto [rc, out] = runReplay(dir, {"--samples", "10", "--world", "four_rooms"});
  const bool png = fs::exists(dir / "visited.png");
  fs::remove_all(dir);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("steps per room: 0:30 1:10 2:0 3:0 (2 of 4 rooms reached)"), std::string::npos) << out;
  EXPECT_TRUE(png);
}

// core::collectRandom (drs collect) on a real world: what it stores is what the walk did.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "dr_strategy/core/collect.hpp"
#include "dr_strategy/core/error.hpp"
#include "dr_strategy/core/replay.hpp"
#include "dr_strategy/sim/make_env.hpp"

using namespace drs;
namespace fs = std::filesystem;

TEST(Collect, StoresEveryStepOfAHeldRandomWalkWithItsPoses) {
  const fs::path dir = fs::temp_directory_path() / ("drs_test_collect" + std::to_string(::getpid()));
  fs::remove_all(dir);
  sim::EnvOptions eo;
  eo.image_size = 16;
  auto env = sim::makeEnv("four_rooms", eo);
  core::CollectOptions o;
  o.steps = 250;
  o.repeat = 4;
  o.chunk = 100;
  o.seed = 3;
  const std::vector<core::Pose2> visited = core::collectRandom(*env, o, dir.string());
  ASSERT_EQ(visited.size(), 250u);

  core::ReplayConfig c;
  c.capacity = 1000;
  c.chunk = 100;
  c.image_size = 16;
  c.action_dim = env->actionDim();
  c.state_dim = 3;
  core::ReplayBuffer rb(c);
  const core::ReplayLoadReport r = rb.load(dir.string());
  EXPECT_EQ(r.chunks_loaded, 3);  // 100 + 100 + 50
  ASSERT_EQ(rb.size(), 250u);
  EXPECT_TRUE(rb.isFirst(0));
  EXPECT_FALSE(rb.isFirst(1));
  for (std::uint64_t g = 0; g < 250; g += 37) {
    EXPECT_FLOAT_EQ(rb.state(g)[0], static_cast<float>(visited[g].x)) << g;
    EXPECT_FLOAT_EQ(rb.state(g)[1], static_cast<float>(visited[g].y)) << g;
  }
  // The action that led to step g is held for 4 steps: 1-4, 5-8, ... share one.
  for (int d = 0; d < 2; ++d) {
    EXPECT_EQ(rb.action(1)[d], rb.action(4)[d]);
    EXPECT_NE(rb.action(4)[d], rb.action(5)[d]);
    EXPECT_EQ(rb.action(5)[d], rb.action(8)[d]);
  }
  std::ifstream meta(dir / "replay.yaml");
  std::stringstream text;
  text << meta.rdbuf();
  EXPECT_NE(text.str().find("repeat: 4"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("world: four_rooms"), std::string::npos) << text.str();
  o.repeat = 0;
  EXPECT_THROW(core::collectRandom(*env, o, dir.string()), core::InvalidInput);
  fs::remove_all(dir);
}

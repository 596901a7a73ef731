#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dr_strategy/core/error.hpp"
#include "dr_strategy/sim/envs.hpp"
#include "dr_strategy/sim/make_env.hpp"

using namespace drs;
using namespace drs::sim;

namespace {
std::unique_ptr<MazeEnv> maze(const std::string& name = "maze_7x7", int size = 64) {
  return std::make_unique<MazeEnv>(WorldSpec::load(resolveWorldPath(name)), size);
}
bool inFreeCell(const MazeEnv& env, const core::Pose2& p) {
  const MazeSpec& m = env.spec().maze;
  int col = static_cast<int>(std::floor(p.x / m.cell));
  int row = m.rows() - 1 - static_cast<int>(std::floor(p.y / m.cell));
  return !m.isWall(row, col);
}
}  // namespace

TEST(MazeEnv, RollsForwardAndSteers) {
  auto env = maze();
  env->reset(0);  // cell [3, 3] = (7, 7), facing east along the corridor to [3, 5]
  core::Pose2 p0 = env->state().pose;
  for (int i = 0; i < 4; ++i) env->step({1.0f, 0.0f});
  core::Pose2 p1 = env->state().pose;
  EXPECT_GT(p1.x - p0.x, 1.0);           // rolled east
  EXPECT_NEAR(p1.y, p0.y, 0.05);         // straight
  env->step({0.0f, 1.0f});               // steer left: 120 deg/s for 0.25 s = 30 deg
  EXPECT_NEAR(env->state().pose.yaw, M_PI / 6, 1e-6);
  EXPECT_DOUBLE_EQ(env->stepSeconds(), 0.25);
}

TEST(MazeEnv, WallsStopTheBall) {
  auto env = maze();
  env->reset(0);
  // Roll east into the wall at cell [3, 6] (x from 12): the ball stops at 12 - radius.
  for (int i = 0; i < 40; ++i) {
    env->step({1.0f, 0.0f});
    ASSERT_TRUE(inFreeCell(*env, env->state().pose));
  }
  EXPECT_LT(env->state().pose.x, 12.0 - 0.25 + 0.02);
  EXPECT_GT(env->state().pose.x, 11.0);
  EXPECT_EQ(env->physicsResets(), 0);
  // Random driving for a while never leaves the free cells.
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-1, 1);
  for (int i = 0; i < 2000; ++i) {
    env->step({u(rng), u(rng)});
    ASSERT_TRUE(inFreeCell(*env, env->state().pose)) << i;
  }
}

TEST(MazeEnv, CorridorsLeadToTheGoals) {
  auto env = maze();
  env->reset(0);
  // Scripted: east to [3, 5], then north through [2, 5] to the dead end [1, 5], facing north.
  auto drive = [&](double tx, double ty) {
    for (int i = 0; i < 60; ++i) {
      core::Pose2 p = env->state().pose;
      double dx = tx - p.x, dy = ty - p.y;
      if (std::abs(dx) + std::abs(dy) < 0.05) break;
      double want = std::atan2(dy, dx), err = core::wrapAngle(want - p.yaw);
      float steer = static_cast<float>(std::max(-1.0, std::min(1.0, err / (M_PI / 6))));
      float fwd = std::abs(err) < 0.3 ? static_cast<float>(std::min(1.0, std::hypot(dx, dy) / 0.5)) : 0.0f;
      env->step({fwd, steer});
    }
  };
  auto c35 = env->spec().maze.cellCenter(3, 5), c15 = env->spec().maze.cellCenter(1, 5);
  drive(c35.first, c35.second);
  drive(c15.first, c15.second);
  for (int i = 0; i < 12; ++i) {  // settle and turn to face north
    double err = core::wrapAngle(M_PI / 2 - env->state().pose.yaw);
    env->step({0.0f, static_cast<float>(std::max(-1.0, std::min(1.0, err / (M_PI / 6))))});
  }
  const core::Goal& g = env->goals()[0];  // dead_end_ne
  EXPECT_TRUE(env->success(g, env->state())) << env->state().pose.x << " " << env->state().pose.y
                                             << " " << env->state().pose.yaw;
  core::WorldState turned = env->state();
  turned.pose.yaw += M_PI / 2;  // facing west: heading error 90 > 45 degrees
  EXPECT_FALSE(env->success(g, turned));
}

TEST(MazeEnv, SameSeedAndActionsGiveTheSamePixels) {
  auto a = maze("maze_15x15"), b = maze("maze_15x15");
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(-1, 1);
  a->reset(1);
  b->reset(1);
  for (int i = 0; i < 300; ++i) {
    std::vector<float> act = {u(rng), u(rng)};
    core::Observation oa = a->step(act), ob = b->step(act);
    ASSERT_EQ(oa.image.data, ob.image.data) << i;
    ASSERT_EQ(oa.state.pose.x, ob.state.pose.x) << i;
  }
}

TEST(MazeEnv, FirstPersonViewShowsWallSkyAndFloor) {
  auto env = maze();
  const MazeSpec& m = env->spec().maze;
  // At the start cell [3, 3] facing north: cell [2, 3] is free and [1, 3] too, [0, 3] is the
  // border wall 4 units ahead. Facing south: wall [4, 3] one unit ahead fills the middle.
  core::WorldState s;
  auto c = m.cellCenter(3, 3);
  s.pose = core::Pose2{c.first, c.second, -M_PI / 2};
  core::Image img = env->renderState(s);
  const Color wall = m.wall_colors[m.region(4, 3)];
  const std::uint8_t* mid = img.at(32, 32);
  // y faces are shaded 0.65.
  EXPECT_NEAR(mid[0], wall.r * 0.65 * 255, 2);
  EXPECT_NEAR(mid[1], wall.g * 0.65 * 255, 2);
  EXPECT_NEAR(mid[2], wall.b * 0.65 * 255, 2);
  // Floor at the bottom of the image: the start cell's floor colour.
  const Color floor = m.floor_colors[m.region(3, 3)];
  const std::uint8_t* bottom = img.at(32, 63);
  EXPECT_NEAR(bottom[0], floor.r * 255, 2);
  // Facing north down the open corridor: sky at the top.
  s.pose.yaw = M_PI / 2;
  core::Image north = env->renderState(s);
  EXPECT_NEAR(north.at(32, 0)[2], m.sky.b * 255, 2);
  EXPECT_NE(north.data, img.data);
}

TEST(MazeEnv, BadActionsAreRefused) {
  auto env = maze();
  env->reset(0);
  core::Pose2 p = env->state().pose;
  EXPECT_THROW(env->step({2.0f, 0.0f}), core::InvalidInput);
  EXPECT_THROW(env->step({0.0f, INFINITY}), core::InvalidInput);
  EXPECT_THROW(env->step({}), core::InvalidInput);
  EXPECT_DOUBLE_EQ(env->state().pose.x, p.x);
}

TEST(MazeEnv, CheckStateRefusesPosesInsideWalls) {
  auto env = maze();
  core::WorldState s = env->reset(0).state;
  EXPECT_NO_THROW(env->checkState(s));
  s.pose.x = s.pose.y = 1.0;  // cell (row max, col 0) is the outer wall of the 7x7 layout
  EXPECT_THROW(env->checkState(s), core::InvalidInput);
  s.pose.x = -50;
  EXPECT_THROW(env->checkState(s), core::InvalidInput);
}

TEST(MazeEnv, NearStartsPutTheBallThereAndItRollsFromThere) {
  auto env = maze();
  const core::Goal& g = env->goals()[0];
  const core::Observation o = env->resetNear(g, 1.0, 3);
  EXPECT_NEAR(std::hypot(o.state.pose.x - g.state.pose.x, o.state.pose.y - g.state.pose.y), 1.0, 1e-9);
  EXPECT_NO_THROW(env->checkState(o.state));
  // The physics ball was moved too: one still step stays (about) where the start is.
  const core::Observation s = env->step({0.0f, 0.0f});
  EXPECT_NEAR(s.state.pose.x, o.state.pose.x, 0.05);
  EXPECT_NEAR(s.state.pose.y, o.state.pose.y, 0.05);
}

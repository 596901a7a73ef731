#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "dr_strategy/core/error.hpp"
#include "dr_strategy/sim/envs.hpp"
#include "dr_strategy/sim/make_env.hpp"
#include "../../src/sim/physics.hpp"

using namespace drs;
using namespace drs::sim;

namespace {
std::unique_ptr<RoomsEnv> rooms(const std::string& name = "four_rooms", int size = 64) {
  return std::make_unique<RoomsEnv>(WorldSpec::load(resolveWorldPath(name)), size);
}
// Turns to face `yaw` exactly (15 degree steps) with zero forward motion.
void face(core::Env& env, double yaw) {
  for (int i = 0; i < 30; ++i) {
    double d = core::wrapAngle(yaw - env.state().pose.yaw);
    if (std::abs(d) < 1e-9) return;
    float a = static_cast<float>(std::max(-1.0, std::min(1.0, d / (15.0 * M_PI / 180.0))));
    env.step({0.0f, a});
  }
}
// Walks towards (x, y) in straight moves of at most 1 unit; returns the final pose.
core::Pose2 walkTo(core::Env& env, double x, double y, int max_steps = 200) {
  for (int i = 0; i < max_steps; ++i) {
    core::Pose2 p = env.state().pose;
    double dx = x - p.x, dy = y - p.y, d = std::hypot(dx, dy);
    if (d < 1e-6) break;
    face(env, std::atan2(dy, dx));
    env.step({static_cast<float>(std::min(1.0, d)), 0.0f});
  }
  return env.state().pose;
}
}  // namespace

TEST(RoomsEnv, ObservationIsTheRequestedSizeAndRgb) {
  auto env = rooms("four_rooms", 32);
  core::Observation o = env->reset(0);
  EXPECT_EQ(o.image.width, 32);
  EXPECT_EQ(o.image.height, 32);
  EXPECT_EQ(o.image.data.size(), 32u * 32u * 3u);
  EXPECT_TRUE(o.is_first);
  EXPECT_DOUBLE_EQ(o.state.pose.x, 2.5);
  EXPECT_EQ(env->actionDim(), 2);
}

TEST(RoomsEnv, TurnsThenMovesForward) {
  auto env = rooms();
  env->reset(0);
  env->step({1.0f, 0.0f});  // heading 0: +x
  EXPECT_NEAR(env->state().pose.x, 3.5, 1e-9);
  env->step({0.5f, 1.0f});  // turn 15 degrees, then 0.5 forward
  EXPECT_NEAR(env->state().pose.yaw, 15.0 * M_PI / 180.0, 1e-9);
  EXPECT_NEAR(env->state().pose.x, 3.5 + 0.5 * std::cos(M_PI / 12), 1e-9);
  EXPECT_NEAR(env->state().pose.y, 2.5 + 0.5 * std::sin(M_PI / 12), 1e-9);
}

TEST(RoomsEnv, WallsStopTheAgentAndTheMoveIsRejected) {
  auto env = rooms();
  env->reset(0);
  // Walk east along y = 2.5: the wall between rooms 0 and 1 starts at x = 14.25.
  for (int i = 0; i < 40; ++i) env->step({1.0f, 0.0f});
  core::Pose2 p = env->state().pose;
  EXPECT_LT(p.x, 14.25 - 0.25 + 1e-9);
  EXPECT_GT(p.x, 12.0);  // it did walk up to the wall
  // The rejected move leaves the pose exactly where it was.
  env->step({1.0f, 0.0f});
  EXPECT_DOUBLE_EQ(env->state().pose.x, p.x);
  // A turn that comes with a rejected move is rejected too (the official turn_and_move_agent).
  env->step({1.0f, 0.5f});
  EXPECT_DOUBLE_EQ(env->state().pose.x, p.x);
  EXPECT_DOUBLE_EQ(env->state().pose.yaw, p.yaw);
  // Turning in place still works against the wall.
  env->step({0.0f, 1.0f});
  EXPECT_NEAR(env->state().pose.yaw, core::wrapAngle(p.yaw + M_PI / 12), 1e-9);
  // Walk south into the outer wall.
  face(*env, -M_PI / 2);
  for (int i = 0; i < 10; ++i) env->step({1.0f, 0.0f});
  EXPECT_GE(env->state().pose.y, 0.25 - 1e-9);
}

TEST(RoomsEnv, DoorsLetTheAgentThrough) {
  auto env = rooms();
  env->reset(0);
  // Door between rooms 0 and 1 is centred at y = 7.125 on the wall x in [14.25, 15].
  walkTo(*env, 12.0, 7.125);
  core::Pose2 p = walkTo(*env, 18.0, 7.125);
  EXPECT_NEAR(p.x, 18.0, 1e-6);
  // And the door between rooms 1 and 3 (x = 22.125, wall y in [14.25, 15]).
  walkTo(*env, 22.125, 12.0);
  p = walkTo(*env, 22.125, 18.0);
  EXPECT_NEAR(p.y, 18.0, 1e-6);
  // Reach a goal: room 3's centre goal, and the success rule accepts it.
  const core::Goal& g = env->goals()[6];
  walkTo(*env, g.state.pose.x, g.state.pose.y);
  EXPECT_TRUE(env->success(g, env->state()));
}

TEST(RoomsEnv, OdeCollisionAgreesWithTheGeometry) {
  WorldSpec w = WorldSpec::load(resolveWorldPath("nine_rooms"));
  const double r = w.rooms.agent_radius;
  OdeWalls walls(wallBoxes(w), r);
  auto b = worldBounds(w);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(b[0] + r, b[2] - r), uy(b[1] + r, b[3] - r);
  int blocked = 0;
  for (int i = 0; i < 2000; ++i) {
    double x = ux(rng), y = uy(rng);
    bool hit = walls.overlaps(x, y, 0.5);
    ASSERT_EQ(hit, !isFree(w, x, y, r)) << "at (" << x << ", " << y << ")";
    blocked += hit;
  }
  EXPECT_GT(blocked, 50);  // the sample does reach the walls
}

TEST(RoomsEnv, SameSeedAndActionsGiveTheSamePixels) {
  auto a = rooms(), b = rooms();
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1, 1);
  std::vector<std::vector<float>> actions(300);
  for (auto& act : actions) act = {u(rng), u(rng)};
  core::Observation oa = a->reset(5), ob = b->reset(5);
  EXPECT_EQ(oa.image.data, ob.image.data);
  bool moved = false;
  for (auto& act : actions) {
    oa = a->step(act);
    ob = b->step(act);
    ASSERT_EQ(oa.image.data, ob.image.data);
    ASSERT_EQ(oa.state.pose.x, ob.state.pose.x);
    moved |= std::abs(oa.state.pose.x - 2.5) > 1.0;
  }
  EXPECT_TRUE(moved);
  // Reset goes back to the start and the start image.
  EXPECT_EQ(a->reset(5).image.data, b->reset(5).image.data);
}

TEST(RoomsEnv, EpisodesEndButTheAgentStays) {
  auto env = rooms();
  env->reset(0);
  core::Observation o;
  for (int i = 0; i < env->episodeLength(); ++i) {
    o = env->step({0.3f, 0.2f});
    if (i + 1 < env->episodeLength()) {
      ASSERT_FALSE(o.is_last) << i;
    }
  }
  EXPECT_TRUE(o.is_last);
  core::Pose2 before = env->state().pose;
  core::Observation next = env->step({0.0f, 0.0f});
  EXPECT_TRUE(next.is_first);
  EXPECT_FALSE(next.is_last);
  EXPECT_DOUBLE_EQ(next.state.pose.x, before.x);  // no teleport to the start
}

TEST(RoomsEnv, BadActionsAreRefusedAndChangeNothing) {
  auto env = rooms();
  env->reset(0);
  env->step({1.0f, 0.3f});
  core::WorldState s = env->state();
  EXPECT_THROW(env->step({1.0f}), core::InvalidInput);
  EXPECT_THROW(env->step({1.0f, 0.0f, 0.0f}), core::InvalidInput);
  EXPECT_THROW(env->step({NAN, 0.0f}), core::InvalidInput);
  EXPECT_THROW(env->step({0.0f, 1.5f}), core::InvalidInput);
  EXPECT_DOUBLE_EQ(env->state().pose.x, s.pose.x);
  EXPECT_DOUBLE_EQ(env->state().pose.yaw, s.pose.yaw);
  core::Observation o = env->step({0.0f, 0.0f});
  EXPECT_EQ(o.step, 2u);  // the refused actions did not count as steps
}

TEST(RoomsEnv, SuccessRuleIsL1Distance) {
  auto env = rooms();
  const core::Goal& g = env->goals()[0];
  core::WorldState s = g.state;
  EXPECT_TRUE(env->success(g, s));
  s.pose.x += 0.05;
  s.pose.y += 0.04;
  s.pose.yaw = 2.0;  // heading is ignored in the rooms
  EXPECT_TRUE(env->success(g, s));
  s.pose.y += 0.02;  // L1 = 0.11
  EXPECT_FALSE(env->success(g, s));
}

TEST(RoomsEnv, ViewIsAWorldAlignedFiveUnitWindowAroundTheAgent) {
  auto env = rooms("four_rooms", 64);
  const WorldSpec& w = env->spec();
  // Room 0's centre box (index 4) sits at (7.4, 7.4), side 2, as in the official rooms: seen
  // from its centre it fills the middle, 2 / 5 * 64 = 25.6 pixels wide.
  ASSERT_DOUBLE_EQ(w.rooms.box_size, 2.0);
  core::WorldState s;
  s.pose = core::Pose2{7.4, 7.4, 0.0};
  core::Image img = env->renderState(s);
  const Color c = w.rooms.box_colors[0][4];
  auto near = [](std::uint8_t v, float f) { return std::abs(v - f * 255.0f) <= 2.0f; };
  const std::uint8_t* mid = img.at(32, 32);
  EXPECT_TRUE(near(mid[0], c.r) && near(mid[1], c.g) && near(mid[2], c.b));
  int box_px = 0;
  for (int x = 0; x < 64; ++x) {
    const std::uint8_t* p = img.at(x, 32);
    box_px += near(p[0], c.r) && near(p[1], c.g) && near(p[2], c.b);
  }
  EXPECT_NEAR(box_px, 2.0 / 5.0 * 64, 1.5);
  // Heading does not rotate the view.
  s.pose.yaw = 1.0;
  EXPECT_EQ(env->renderState(s).data, img.data);
  // Shift the agent 2 units west: the box moves right by 2 / 5 * 64 = 25.6 pixels.
  s.pose.x -= 2.0;
  core::Image shifted = env->renderState(s);
  const std::uint8_t* q = shifted.at(32 + 26, 32);
  EXPECT_TRUE(near(q[0], c.r) && near(q[1], c.g) && near(q[2], c.b));
  // Outer wall: from (0.5, 7) the left part of the window shows the dark wall then black.
  s.pose = core::Pose2{0.5, 7.0, 0.0};
  core::Image edge = env->renderState(s);
  EXPECT_LT(edge.at(1, 32)[0] + edge.at(1, 32)[1], 20);  // outside the world: black
}

TEST(RoomsEnv, TheMarkedVariantDrawsTheAgentPointingAlongItsHeading) {
  auto env = rooms("four_rooms_marked", 32);
  core::WorldState s;
  s.pose = core::Pose2{4.0, 10.0, 0.0};  // open floor
  core::Image east = env->renderState(s);
  s.pose.yaw = M_PI / 2;
  core::Image north = env->renderState(s);
  EXPECT_NE(east.data, north.data);
  // A white dart at the centre, its tip ahead: the 2x2 pixels 1-3 pixels ahead of the centre
  // are much brighter than those 1-3 pixels behind it (the notch), along either heading.
  auto block = [](const core::Image& img, int x0, int y0) {
    int sum = 0;
    for (int y = y0; y < y0 + 2; ++y)
      for (int x = x0; x < x0 + 2; ++x) sum += img.at(x, y)[0] + img.at(x, y)[1] + img.at(x, y)[2];
    return sum / 12.0;
  };
  EXPECT_GT(block(east, 17, 15) - block(east, 13, 15), 40.0);   // +x is right in the image
  EXPECT_GT(block(north, 15, 13) - block(north, 15, 17), 40.0);  // +y is up (row 0 at the top)
  EXPECT_LT(std::abs(block(east, 15, 13) - block(east, 15, 17)), 20.0);  // symmetric across
  // Outside the dart the view is the unmarked world's.
  auto plain = rooms("four_rooms", 32);
  core::Image bare = plain->renderState(s);
  int differ = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x)
      if (std::abs(x - 16) > 5 || std::abs(y - 16) > 5) differ += std::memcmp(bare.at(x, y), north.at(x, y), 3) != 0;
  EXPECT_EQ(differ, 0);
}

TEST(RoomsEnv, TheEgoVariantTurnsTheViewSoThatTheHeadingPointsUp) {
  auto ego = rooms("four_rooms_ego", 32);
  auto plain = rooms("four_rooms", 32);
  core::WorldState s;
  s.pose = core::Pose2{5.0, 5.0, 0.0};  // a box and the checker in view
  const core::Image world = plain->renderState(s);
  // Heading north: up is +y in both views.
  s.pose.yaw = M_PI / 2;
  const core::Image north = ego->renderState(s);
  // Heading east: +x is up, so the ego pixel (c, r) shows what the world-aligned pixel
  // (31 - r, c) shows (a quarter turn of the image).
  s.pose.yaw = 0.0;
  const core::Image east = ego->renderState(s);
  EXPECT_NE(east.data, world.data);
  int north_off = 0, east_off = 0;
  for (int r = 0; r < 32; ++r)
    for (int c = 0; c < 32; ++c)
      for (int k = 0; k < 3; ++k) {
        north_off += std::abs(int(north.at(c, r)[k]) - int(world.at(c, r)[k])) > 12;
        east_off += std::abs(int(east.at(c, r)[k]) - int(world.at(31 - r, c)[k])) > 12;
      }
  EXPECT_LE(north_off, 32);  // edges may land a sample apart; the scene is the same
  EXPECT_LE(east_off, 32);
  // Moving forward, what was ahead comes down the view: 2.5 units ahead (16 pixels at 5 units
  // per 32) the top half of the view is the bottom half, whichever way the agent heads.
  for (double yaw : {0.0, 2.0}) {
    s.pose = core::Pose2{5.0, 5.0, yaw};
    const core::Image here = ego->renderState(s);
    s.pose.x += 2.5 * std::cos(yaw);
    s.pose.y += 2.5 * std::sin(yaw);
    const core::Image ahead = ego->renderState(s);
    int off = 0;
    for (int r = 16; r < 32; ++r)
      for (int c = 0; c < 32; ++c)
        for (int k = 0; k < 3; ++k) off += std::abs(int(ahead.at(c, r)[k]) - int(here.at(c, r - 16)[k])) > 12;
    EXPECT_LE(off, 48) << "yaw " << yaw;
  }
}

TEST(RoomsEnv, CheckStateRefusesPosesInsideWallsOrOutsideTheWorld) {
  auto env = rooms();
  core::WorldState free_pose;
  free_pose.pose = {2.5, 2.5, 0.0};
  EXPECT_NO_THROW(env->checkState(free_pose));
  for (core::Pose2 bad : {core::Pose2{15.0, 2.5, 0.0}, core::Pose2{-3.0, 2.5, 0.0}, core::Pose2{2.5, 100.0, 0.0}, core::Pose2{NAN, 2.5, 0.0},
                    core::Pose2{2.5, 2.5, INFINITY}}) {
    core::WorldState s;
    s.pose = bad;
    try {
      env->checkState(s);
      ADD_FAILURE() << "accepted x=" << bad.x << " y=" << bad.y << " yaw=" << bad.yaw;
    } catch (const core::InvalidInput& e) {
      const std::string m = e.what();
      EXPECT_TRUE(m.find("wall") != std::string::npos || m.find("not finite") != std::string::npos) << m;
    }
  }
  for (const core::Goal& g : env->goals()) EXPECT_NO_THROW(env->checkState(g.state)) << g.name;
}

TEST(RoomsEnv, NearStartsAreFreePlacesAtTheRadiusWithAClearLineToTheGoal) {
  auto env = rooms("four_rooms", 16);
  const double R = 3.0, r = env->spec().rooms.agent_radius;
  for (const core::Goal& g : env->goals()) {
    std::vector<core::Pose2> seen;
    for (std::uint64_t seed = 0; seed < 6; ++seed) {
      env->step({1.0f, 0.0f});  // the start does not depend on where the agent was
      const core::Observation o = env->resetNear(g, R, seed);
      const core::Pose2 p = o.state.pose;
      EXPECT_TRUE(o.is_first);
      EXPECT_NEAR(std::hypot(p.x - g.state.pose.x, p.y - g.state.pose.y), R, 1e-9) << g.name;
      EXPECT_NO_THROW(env->checkState(o.state)) << g.name;
      for (int i = 0; i <= 100; ++i) {
        const double f = i / 100.0;
        EXPECT_TRUE(isFree(env->spec(), p.x + f * (g.state.pose.x - p.x), p.y + f * (g.state.pose.y - p.y), r))
            << g.name << " seed " << seed << ": the line to the goal crosses a wall";
      }
      EXPECT_DOUBLE_EQ(env->state().pose.x, p.x);
      // The same seed gives the same place, bit for bit; another seed another place.
      EXPECT_EQ(env->resetNear(g, R, seed).image.data, o.image.data);
      for (const core::Pose2& q : seen) EXPECT_FALSE(q.x == p.x && q.y == p.y);
      seen.push_back(p);
    }
  }
  // A radius no free line fits in, and nonsense radii, are refused with the reason.
  try {
    env->resetNear(env->goals()[0], 40.0, 0);
    ADD_FAILURE() << "a 40-unit near start was found in a 14.25-unit room";
  } catch (const core::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("clear line"), std::string::npos) << e.what();
  }
  for (double bad : {0.0, -1.0, std::nan("")}) EXPECT_THROW(env->resetNear(env->goals()[0], bad, 0), core::InvalidInput) << bad;
}

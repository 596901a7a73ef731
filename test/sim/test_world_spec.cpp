#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <regex>

#include "dr_strategy/core/error.hpp"
#include "dr_strategy/sim/make_env.hpp"
#include "dr_strategy/sim/world_spec.hpp"

using namespace drs;
using namespace drs::sim;

namespace {
std::string readWorld(const std::string& name) {
  std::ifstream f(resolveWorldPath(name));
  return std::string(std::istreambuf_iterator<char>(f), {});
}
// The error message of parsing `text`, or "" if it parsed.
std::string parseError(const std::string& text) {
  try {
    WorldSpec::parse(text, "bad.yaml");
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(WorldSpec, AllWorldsLoadWithThePapersNumbers) {
  struct Expect {
    const char* name;
    size_t goals, connections;
    int rows;
  };
  for (auto e : {Expect{"four_rooms", 8, 4, 2}, Expect{"nine_rooms", 18, 12, 3},
                 Expect{"spiral_nine_rooms", 18, 8, 3}, Expect{"twenty_five_rooms", 25, 40, 5}}) {
    WorldSpec w = WorldSpec::load(resolveWorldPath(e.name));
    EXPECT_EQ(w.type, WorldType::Rooms) << e.name;
    EXPECT_EQ(w.goals.size(), e.goals) << e.name;
    EXPECT_EQ(w.rooms.connections.size(), e.connections) << e.name;
    EXPECT_EQ(w.rooms.rows, e.rows) << e.name;
    EXPECT_DOUBLE_EQ(w.rooms.cell, 15.0);
    EXPECT_DOUBLE_EQ(w.rooms.room_size, 14.25);
    EXPECT_DOUBLE_EQ(w.rooms.door_width, 5.0);
    EXPECT_DOUBLE_EQ(w.start.x, 2.5);
    EXPECT_DOUBLE_EQ(w.success.position_l1, 0.1);
    EXPECT_EQ(w.goal_step_limit, 1000);
    EXPECT_EQ(w.goal_trials, 3);
  }
  WorldSpec nine = WorldSpec::load(resolveWorldPath("nine_rooms"));
  // room (i, j) = (1, 2): goals at (15 (j + .5) - .5, 15 (i + .5) - .5) and (15 (j + .3) - .5, 15 (i + .7) - .5)
  EXPECT_NEAR(nine.goals[10].state.pose.x, 37.0, 1e-9);
  EXPECT_NEAR(nine.goals[10].state.pose.y, 22.0, 1e-9);
  EXPECT_NEAR(nine.goals[11].state.pose.x, 34.0, 1e-9);
  EXPECT_NEAR(nine.goals[11].state.pose.y, 25.0, 1e-9);

  WorldSpec m7 = WorldSpec::load(resolveWorldPath("maze_7x7"));
  EXPECT_EQ(m7.type, WorldType::Maze);
  EXPECT_EQ(m7.goals.size(), 5u);
  EXPECT_EQ(m7.maze.rows(), 7);
  EXPECT_EQ(m7.episode_length, 500);
  EXPECT_DOUBLE_EQ(m7.success.heading_deg, 45.0);
  WorldSpec m15 = WorldSpec::load(resolveWorldPath("maze_15x15"));
  EXPECT_EQ(m15.goals.size(), 8u);
  EXPECT_EQ(m15.maze.cols(), 15);
  EXPECT_EQ(m15.episode_length, 1000);
}

TEST(WorldSpec, MazeGoalsAreAtDeadEndsOrFacingAWall) {
  for (const char* name : {"maze_7x7", "maze_15x15"}) {
    WorldSpec w = WorldSpec::load(resolveWorldPath(name));
    for (const core::Goal& g : w.goals) {
      const double c = w.maze.cell;
      int col = static_cast<int>(g.state.pose.x / c);
      int row = w.maze.rows() - 1 - static_cast<int>(g.state.pose.y / c);
      int dc = static_cast<int>(std::lround(std::cos(g.state.pose.yaw)));
      int dr = -static_cast<int>(std::lround(std::sin(g.state.pose.yaw)));
      EXPECT_TRUE(w.maze.isWall(row + dr, col + dc)) << name << " " << g.name << " does not face a wall";
    }
  }
}

TEST(WorldSpec, MissingFieldIsNamed) {
  std::string text = std::regex_replace(readWorld("four_rooms"), std::regex("\n  door_width: [^\n]*"), "");
  EXPECT_NO_THROW(WorldSpec::parse(text, "ok.yaml"));  // optional, has a default
  text = std::regex_replace(readWorld("four_rooms"), std::regex("\nepisode_length: [^\n]*"), "");
  std::string msg = parseError(text);
  EXPECT_NE(msg.find("bad.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("episode_length"), std::string::npos) << msg;
  EXPECT_NE(msg.find("missing"), std::string::npos) << msg;
}

TEST(WorldSpec, WrongTypeNamesFieldAndValue) {
  std::string text = std::regex_replace(readWorld("four_rooms"), std::regex("grid: \\[2, 2\\]"), "grid: [2, two]");
  std::string msg = parseError(text);
  EXPECT_NE(msg.find("rooms.grid[1]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("two"), std::string::npos) << msg;
}

TEST(WorldSpec, GoalInsideAWallIsRefused) {
  // x = 14.6 lies in the wall between rooms 0 and 1.
  std::string text = std::regex_replace(readWorld("four_rooms"), std::regex("x: 7.00, y: 7.00"), "x: 14.60, y: 2.00");
  std::string msg = parseError(text);
  EXPECT_NE(msg.find("goals[0]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("inside a wall"), std::string::npos) << msg;
  text = std::regex_replace(readWorld("maze_7x7"), std::regex("cell: \\[1, 5\\]"), "cell: [0, 5]");
  msg = parseError(text);
  EXPECT_NE(msg.find("goals[0].cell"), std::string::npos) << msg;
}

TEST(WorldSpec, BadConnectionsAndLayoutsAreRefused) {
  std::string text = std::regex_replace(readWorld("four_rooms"), std::regex("\\[0, 1\\], \\[0, 2\\]"), "[0, 3], [0, 2]");
  EXPECT_NE(parseError(text).find("not adjacent"), std::string::npos) << parseError(text);
  text = std::regex_replace(readWorld("maze_7x7"), std::regex("#\\.\\.\\.#\\.#\n"), "#...#.\n", std::regex_constants::format_first_only);
  EXPECT_NE(parseError(text).find("maze.layout"), std::string::npos) << parseError(text);
  text = std::regex_replace(readWorld("four_rooms"), std::regex("type: rooms"), "type: ocean");
  EXPECT_NE(parseError(text).find("type"), std::string::npos);
  // 5-unit boxes centred 2.4 units from a wall would reach into it.
  text = std::regex_replace(readWorld("four_rooms"), std::regex("box_size: 2.0 "), "box_size: 5.0 ");
  EXPECT_NE(parseError(text).find("rooms.box_size"), std::string::npos) << parseError(text);
  EXPECT_NE(parseError(text).find("past the room's walls"), std::string::npos) << parseError(text);
  EXPECT_NE(parseError("name: x\n").find("missing"), std::string::npos);
  EXPECT_NE(parseError("{{{").find("not valid YAML"), std::string::npos);
}

TEST(WorldSpec, UnknownWorldListsTheKnownOnes) {
  try {
    resolveWorldPath("atlantis");
    FAIL();
  } catch (const core::ConfigError& e) {
    std::string m = e.what();
    EXPECT_NE(m.find("atlantis"), std::string::npos) << m;
    EXPECT_NE(m.find("four_rooms"), std::string::npos) << m;
  }
}

TEST(WorldSpec, ABaseWorldHoldsWhatTheFileDoesNotSay) {
  WorldSpec base = WorldSpec::load(resolveWorldPath("four_rooms"));
  WorldSpec marked = WorldSpec::load(resolveWorldPath("four_rooms_marked"));
  EXPECT_EQ(marked.name, "four_rooms_marked");
  EXPECT_DOUBLE_EQ(base.rooms.agent_marker, 0.0);  // the paper's view: agent not drawn
  EXPECT_GT(marked.rooms.agent_marker, 0.0);
  // Everything else is the base's: maps merge key by key (rooms.grid stays), lists carry over.
  EXPECT_EQ(marked.rooms.rows, base.rooms.rows);
  EXPECT_EQ(marked.rooms.connections, base.rooms.connections);
  ASSERT_EQ(marked.goals.size(), base.goals.size());
  EXPECT_EQ(marked.goals[3].name, base.goals[3].name);
  EXPECT_DOUBLE_EQ(marked.success.position_l1, base.success.position_l1);
}

TEST(WorldSpec, AMissingOrCyclicBaseIsNamed) {
  const std::string dir = testing::TempDir();
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name + ".yaml") << text;
    return dir + "/" + name + ".yaml";
  };
  auto error = [](const std::string& path) -> std::string {
    try {
      WorldSpec::load(path);
    } catch (const core::ConfigError& e) {
      return e.what();
    }
    return "";
  };
  std::string msg = error(write("orphan", "base: nowhere\nname: orphan\n"));
  EXPECT_NE(msg.find("orphan.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("nowhere.yaml"), std::string::npos) << msg;
  write("loop_a", "base: loop_b\n");
  msg = error(write("loop_b", "base: loop_a\n"));
  EXPECT_NE(msg.find("cycle"), std::string::npos) << msg;
  std::string marker = std::regex_replace(readWorld("four_rooms"), std::regex("  view_size: 5.0"),
                                          "  view_size: 5.0\n  agent_marker: 4.0");
  EXPECT_NE(parseError(marker).find("agent_marker"), std::string::npos) << parseError(marker);
}

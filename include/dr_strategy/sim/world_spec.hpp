#pragma once
// WorldSpec: the immutable description of a world, read from worlds/*.yaml. No layout lives in
// code: rooms, doors, colours, maze layouts, goals and success rules are all data.
#include <algorithm>
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "dr_strategy/core/types.hpp"

namespace drs::sim {

/// An RGB colour with components in [0, 1].
struct Color {
  float r = 0, g = 0, b = 0;
};

/// Kinds of world; each has its own Env class.
enum class WorldType { Rooms, Maze, Kitchen };

/// What a SceneBox is, for rendering order and rviz markers.
enum class BoxKind { Floor, Wall, Decoration };

/// An axis-aligned box of the scene, in world coordinates (z up).
struct SceneBox {
  std::array<double, 3> min{}, max{};
  Color color;
  BoxKind kind = BoxKind::Wall;
};

/// 2D rooms on a grid (reference.md, "2D rooms").
struct RoomsSpec {
  int rows = 0, cols = 0;        ///< grid size; room index = row * cols + col, row along +y
  double cell = 15.0;            ///< grid pitch
  double room_size = 14.25;      ///< interior side; the rest of the cell is wall
  double door_width = 5.0;       ///< door opening, centred on the shared wall
  std::vector<std::pair<int, int>> connections;  ///< pairs of adjacent rooms joined by a door
  std::vector<Color> floor_colors;               ///< one per room
  std::vector<std::array<Color, 9>> box_colors;  ///< 9 visual boxes per room on a 3x3 grid
  /// Side of the visual boxes (no collision). The official rooms' boxes are 2 units (2/15 of the
  /// 15-unit cell), centred at (0.16 + i/3) x cell along each axis, i = 0, 1, 2.
  double box_size = 2.0;
  Color wall_color{0.15f, 0.15f, 0.15f};
  Color door_color{0.55f, 0.55f, 0.55f};  ///< floor of the door openings
  double floor_tile = 1.0;       ///< checker tile size on the floors (0 = plain)
  double floor_contrast = 0.15;  ///< darkening of the odd checker tiles
  double agent_radius = 0.25;    ///< collision radius of the agent
  double view_size = 5.0;        ///< side of the top-down window around the agent
  /// Length of an arrow drawn at the agent along its heading (0: not drawn, as the paper).
  /// A drawn agent makes the heading visible in every frame; see README, "Worlds".
  double agent_marker = 0.0;
  /// The top-down view turns with the agent, its heading up in every frame (false: world-aligned,
  /// as the paper). Like a robot's own camera, it shows the heading; see README, "Worlds".
  bool view_turns = false;
  double turn_deg = 15.0;        ///< turn per step at |action[1]| = 1
  double move = 1.0;             ///< forward move per step at |action[0]| = 1
  double step_seconds = 0.1;     ///< simulated time per step (for /clock)

  /// Lower-left corner of room `r`'s interior.
  std::pair<double, double> roomOrigin(int r) const {
    return {(r % cols) * cell, (r / cols) * cell};
  }
};

/// 3D maze from an ASCII layout (reference.md, "3D maze").
struct MazeSpec {
  std::vector<std::string> layout;  ///< rows top (max y) to bottom; '#' wall, anything else free
  double cell = 2.0;                ///< cell side in world units
  double wall_height = 1.5;
  double camera_height = 0.3;
  double fov_deg = 80.0;            ///< vertical field of view
  double ball_radius = 0.25;
  double max_speed = 2.0;           ///< world units per second at |action[0]| = 1
  double max_turn_deg = 120.0;      ///< degrees per second at |action[1]| = 1
  double control_hz = 4.0;
  int substeps = 10;                ///< physics steps per control step
  std::array<Color, 9> wall_colors{};   ///< per region of a 3x3 partition of the maze
  std::array<Color, 9> floor_colors{};  ///< floor blocks, same partition
  Color sky{0.55f, 0.75f, 0.95f};

  int rows() const { return static_cast<int>(layout.size()); }
  int cols() const { return layout.empty() ? 0 : static_cast<int>(layout[0].size()); }
  /// True if cell (row, col) is a wall or outside the layout.
  bool isWall(int row, int col) const {
    return row < 0 || col < 0 || row >= rows() || col >= cols() || layout[row][col] == '#';
  }
  /// World (x, y) of the centre of cell (row, col); row 0 is the top (largest y).
  std::pair<double, double> cellCenter(int row, int col) const {
    return {(col + 0.5) * cell, (rows() - 1 - row + 0.5) * cell};
  }
  /// Region index 0..8 of cell (row, col) in the 3x3 partition.
  int region(int row, int col) const {
    int rr = std::min(2, row * 3 / std::max(1, rows()));
    int cc = std::min(2, col * 3 / std::max(1, cols()));
    return rr * 3 + cc;
  }
};

/// How one kitchen object is compared with a goal (reference.md, RoboKitchen success).
enum class KitchenRule {
  Threshold,   ///< same side of `value` (burner knobs, light switch)
  Tolerance,   ///< |state - goal| < `value` (slide, hinge cabinet, microwave)
  XyDistance,  ///< planar distance of a free body below `value` (kettle)
};

/// An object of the kitchen: a joint of the scene URDF whose value is part of the state.
struct KitchenObject {
  std::string name;   ///< e.g. "microwave"; goals refer to objects by this name
  std::string joint;  ///< joint in the scene URDF (revolute/prismatic: 1 value; floating: 7)
  KitchenRule rule = KitchenRule::Tolerance;
  double value = 0.1;              ///< threshold, tolerance or distance of `rule`
  std::string indicator_link;      ///< optional: a link drawn in `indicator_color` while value > threshold
  Color indicator_color{1, 1, 0};
};

/// One kitchen goal: the objects it changes and their goal values (others stay as at start).
struct KitchenGoalSpec {
  std::vector<std::pair<int, std::vector<double>>> set;  ///< object index -> value (kettle: [x, y])
  bool has_arm_target = false;     ///< goal image shows the tcp at arm_target (IK), else the home pose
  std::array<double, 3> arm_target{};
};

/// RoboKitchen: an arm from a URDF and a scene URDF of articulated objects (reference.md).
struct KitchenSpec {
  std::string arm_urdf, scene_urdf;        ///< absolute paths (relative in the file: to the world file)
  std::string base_link = "panda_link0";   ///< arm chain base (fixed to the world at `base`)
  std::string tip_link = "panda_tcp";      ///< the controlled point
  std::vector<std::string> finger_joints;  ///< prismatic joints driven by action[6]
  std::array<double, 3> base_xyz{};        ///< arm base position in the world
  double base_yaw = 0.0;                   ///< arm base yaw (radians)
  std::vector<double> home;                ///< chain joint values at reset
  double timestep = 0.002;                 ///< physics step (s)
  int frame_skip = 16;                     ///< physics steps per env step
  int action_repeat = 2;                   ///< env steps per agent step
  int solver_iterations = 20;              ///< ODE quick-step iterations per physics step
  double position_step = 0.02;             ///< tcp move per env step at |a| = 1 (m)
  double rotation_step = 0.05;             ///< tcp rotation per env step at |a| = 1 (rad)
  double ik_damping = 0.05;                ///< DLS lambda
  double nullspace_gain = 0.3;             ///< pull towards `home` in the task null space
  double joint_gain = 60.0;                ///< joint velocity = gain * (IK target - q), clipped to the URDF velocity
  std::array<double, 6> workspace{-1, -1, 0, 1, 1, 1};  ///< tcp box {xmin, ymin, zmin, xmax, ymax, zmax}
  std::array<double, 3> camera_eye{}, camera_target{};
  double camera_fov_deg = 45.0;
  Color sky{0.6f, 0.7f, 0.8f};
  bool reset_each_episode = true;          ///< the step after is_last restarts the kitchen (as LEXA)
  std::vector<KitchenObject> objects;      ///< order = order of the object values in the state
  std::vector<KitchenGoalSpec> goals;      ///< parallel to WorldSpec::goals
};

/// When a state counts as reaching a goal.
struct SuccessRule {
  double position_l1 = 0.1;   ///< |dx| + |dy| below this (world units)
  double heading_deg = -1.0;  ///< |yaw difference| below this; negative = heading ignored
  double joint_tolerance = 0.0;  ///< kitchen (unused by rooms and mazes)
};

/// A whole world: immutable once loaded.
struct WorldSpec {
  std::string name;
  std::string file;  ///< where it was loaded from
  WorldType type = WorldType::Rooms;
  core::Pose2 start;
  int episode_length = 1000;
  int goal_step_limit = 1000;
  int goal_trials = 3;
  int supersample = 2;  ///< rooms and mazes render k x k samples per pixel (1 = none)
  std::vector<core::Goal> goals;
  SuccessRule success;
  RoomsSpec rooms;  ///< valid if type == Rooms
  MazeSpec maze;    ///< valid if type == Maze
  KitchenSpec kitchen;  ///< valid if type == Kitchen (goal joint vectors are filled by KitchenEnv)

  /// Loads and validates a world file; throws ConfigError naming the file, field and value.
  /// A file with `base: NAME` holds only what differs from the world file NAME(.yaml) beside it
  /// (or a path): its maps merge into the base's key by key, other values replace the base's.
  static WorldSpec load(const std::string& path);
  /// Parses YAML text (for tests); `name` stands in for the file name in errors.
  static WorldSpec parse(const std::string& yaml_text, const std::string& name);
};

/// The collision walls of a world (rooms: separators with door gaps and the outer frame;
/// maze: one box per wall cell), as boxes.
std::vector<SceneBox> wallBoxes(const WorldSpec& spec);
/// Everything drawn: floors, visual boxes and walls.
std::vector<SceneBox> sceneBoxes(const WorldSpec& spec);
/// True if a disc of `radius` at (x, y) overlaps no wall and lies inside the world.
bool isFree(const WorldSpec& spec, double x, double y, double radius);
/// Axis-aligned bounds of the world: {xmin, ymin, xmax, ymax}.
std::array<double, 4> worldBounds(const WorldSpec& spec);

}  // namespace drs::sim

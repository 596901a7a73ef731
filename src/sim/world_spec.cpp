#include "dr_strategy/sim/world_spec.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "dr_strategy/core/yaml_checks.hpp"
#include "dr_strategy/core/yaml_util.hpp"

namespace drs::sim {

namespace {

constexpr double kDeg = M_PI / 180.0;

Color parseColor(const core::YamlField& f) {
  std::vector<double> v = f.as<std::vector<double>>();
  if (v.size() != 3) f.fail("expected a colour [r, g, b] with 3 values in 0..255");
  for (double c : v)
    if (c < 0 || c > 255) f.fail("colour values must be in 0..255");
  return Color{static_cast<float>(v[0] / 255.0), static_cast<float>(v[1] / 255.0),
               static_cast<float>(v[2] / 255.0)};
}

double positive(const core::YamlField& parent, const std::string& key, double fallback) {
  return parent.has(key) ? core::positiveNumber(parent[key]) : fallback;
}

template <size_t N>
std::array<Color, N> parseColors(const core::YamlField& f) {
  if (!f.isSequence() || f.size() != N) f.fail("expected a list of " + std::to_string(N) + " colours");
  std::array<Color, N> out;
  for (size_t i = 0; i < N; ++i) out[i] = parseColor(f[i]);
  return out;
}

// Intervals of [a, b] left after removing the (sorted, disjoint) gaps.
std::vector<std::pair<double, double>> subtractGaps(double a, double b,
                                                    std::vector<std::pair<double, double>> gaps) {
  std::sort(gaps.begin(), gaps.end());
  std::vector<std::pair<double, double>> out;
  double cur = a;
  for (auto& g : gaps) {
    if (g.first > cur) out.push_back({cur, g.first});
    cur = std::max(cur, g.second);
  }
  if (cur < b) out.push_back({cur, b});
  return out;
}

SceneBox box(double x0, double y0, double z0, double x1, double y1, double z1, Color c, BoxKind k) {
  SceneBox b;
  b.min = {x0, y0, z0};
  b.max = {x1, y1, z1};
  b.color = c;
  b.kind = k;
  return b;
}

void parseRooms(const core::YamlField& root, WorldSpec& w) {
  core::YamlField f = root["rooms"];
  RoomsSpec& r = w.rooms;
  std::vector<int> grid = f["grid"].as<std::vector<int>>();
  if (grid.size() != 2 || grid[0] < 1 || grid[1] < 1 || grid[0] * grid[1] > 400)
    f["grid"].fail("expected [rows, cols] with positive values (at most 400 rooms)");
  r.rows = grid[0];
  r.cols = grid[1];
  r.cell = positive(f, "cell", r.cell);
  r.room_size = positive(f, "room_size", r.room_size);
  if (r.room_size >= r.cell) f["room_size"].fail("room_size must be smaller than cell (the rest is wall)");
  r.door_width = positive(f, "door_width", r.door_width);
  if (r.door_width >= r.room_size) f["door_width"].fail("door_width must be smaller than room_size");
  r.box_size = positive(f, "box_size", r.box_size);
  // The boxes sit at the official centres, 0.16, 0.49 and 0.83 of a cell from the room's corner.
  if (r.cell * 0.16 - r.box_size / 2 < 0 || r.cell * (0.16 + 2.0 / 3.0) + r.box_size / 2 > r.room_size)
    f["box_size"].fail("boxes of this size at 0.16, 0.49 and 0.83 of the cell would reach past the room's walls");
  r.agent_radius = positive(f, "agent_radius", r.agent_radius);
  if (2 * r.agent_radius >= r.door_width) f["agent_radius"].fail("the agent must fit through a door");
  r.view_size = positive(f, "view_size", r.view_size);
  r.agent_marker = f.get<double>("agent_marker", r.agent_marker);
  if (!(r.agent_marker >= 0) || r.agent_marker > r.view_size / 2)
    f["agent_marker"].fail("expected 0 (no marker) or an arrow length up to half the view");
  r.view_turns = f.get<bool>("view_turns", r.view_turns);
  r.turn_deg = positive(f, "turn_deg", r.turn_deg);
  r.move = positive(f, "move", r.move);
  r.step_seconds = positive(f, "step_seconds", r.step_seconds);
  r.floor_tile = f.get<double>("floor_tile", r.floor_tile);
  if (r.floor_tile < 0) f["floor_tile"].fail("expected 0 (plain) or a positive tile size");
  r.floor_contrast = f.get<double>("floor_contrast", r.floor_contrast);
  if (r.floor_contrast < 0 || r.floor_contrast > 1) f["floor_contrast"].fail("expected a value in [0, 1]");
  if (f.has("wall_color")) r.wall_color = parseColor(f["wall_color"]);
  if (f.has("door_color")) r.door_color = parseColor(f["door_color"]);

  const int n = r.rows * r.cols;
  core::YamlField conns = f["connections"];
  std::set<std::pair<int, int>> seen;
  for (size_t i = 0; i < conns.size(); ++i) {
    std::vector<int> c = conns[i].as<std::vector<int>>();
    if (c.size() != 2) conns[i].fail("expected a pair of room indices");
    int a = std::min(c[0], c[1]), b = std::max(c[0], c[1]);
    if (a < 0 || b >= n) conns[i].fail("room index out of range 0.." + std::to_string(n - 1));
    bool horiz = (b == a + 1) && (a / r.cols == b / r.cols);
    bool vert = (b == a + r.cols);
    if (!horiz && !vert) conns[i].fail("rooms are not adjacent on the grid");
    if (!seen.insert({a, b}).second) conns[i].fail("duplicate connection");
    r.connections.push_back({a, b});
  }

  core::YamlField styles = f["room_styles"];
  if (styles.size() != static_cast<size_t>(n))
    styles.fail("expected one style per room (" + std::to_string(n) + "), got " +
                std::to_string(styles.size()));
  for (size_t i = 0; i < styles.size(); ++i) {
    r.floor_colors.push_back(parseColor(styles[i]["floor"]));
    r.box_colors.push_back(parseColors<9>(styles[i]["boxes"]));
  }

  core::YamlField goals = root["goals"];
  for (size_t i = 0; i < goals.size(); ++i) {
    core::Goal g;
    g.name = goals[i]["name"].as<std::string>();
    g.state.pose.x = goals[i]["x"].as<double>();
    g.state.pose.y = goals[i]["y"].as<double>();
    g.state.pose.yaw = goals[i].get<double>("yaw_deg", 0.0) * kDeg;
    w.goals.push_back(g);
  }
  core::YamlField s = root["start"];
  w.start.x = s["x"].as<double>();
  w.start.y = s["y"].as<double>();
  w.start.yaw = s.get<double>("yaw_deg", 0.0) * kDeg;
}

void parseMaze(const core::YamlField& root, WorldSpec& w) {
  core::YamlField f = root["maze"];
  MazeSpec& m = w.maze;
  core::YamlField lay = f["layout"];
  std::string text = lay.as<std::string>();
  size_t pos = 0;
  while (pos <= text.size()) {
    size_t nl = text.find('\n', pos);
    std::string line = text.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
    while (!line.empty() && (line.back() == ' ' || line.back() == '\r')) line.pop_back();
    if (!line.empty()) m.layout.push_back(line);
    if (nl == std::string::npos) break;
    pos = nl + 1;
  }
  if (m.layout.size() < 3) lay.fail("expected at least 3 rows of '#' (wall) and '.' (free)");
  for (size_t i = 0; i < m.layout.size(); ++i) {
    if (m.layout[i].size() != m.layout[0].size())
      lay.fail("row " + std::to_string(i) + " has " + std::to_string(m.layout[i].size()) +
               " cells, row 0 has " + std::to_string(m.layout[0].size()));
    for (char c : m.layout[i])
      if (c != '#' && c != '.') lay.fail(std::string("unknown cell character '") + c + "' (use '#' or '.')");
  }
  for (int rr = 0; rr < m.rows(); ++rr)
    for (int cc = 0; cc < m.cols(); ++cc)
      if ((rr == 0 || cc == 0 || rr == m.rows() - 1 || cc == m.cols() - 1) && !m.isWall(rr, cc))
        lay.fail("the outer border must be wall: cell [" + std::to_string(rr) + ", " +
                 std::to_string(cc) + "] is free");
  m.cell = positive(f, "cell", m.cell);
  m.wall_height = positive(f, "wall_height", m.wall_height);
  m.camera_height = positive(f, "camera_height", m.camera_height);
  m.fov_deg = positive(f, "fov_deg", m.fov_deg);
  m.ball_radius = positive(f, "ball_radius", m.ball_radius);
  if (2 * m.ball_radius >= m.cell) f["ball_radius"].fail("the ball must fit in a corridor");
  m.max_speed = positive(f, "max_speed", m.max_speed);
  m.max_turn_deg = positive(f, "max_turn_deg", m.max_turn_deg);
  m.control_hz = positive(f, "control_hz", m.control_hz);
  m.substeps = f.get<int>("substeps", m.substeps);
  if (m.substeps < 1 || m.substeps > 100) f["substeps"].fail("expected 1..100");
  m.wall_colors = parseColors<9>(f["wall_colors"]);
  m.floor_colors = parseColors<9>(f["floor_colors"]);
  if (f.has("sky")) m.sky = parseColor(f["sky"]);

  auto cellPose = [&](const core::YamlField& g, core::Pose2& p) {
    core::YamlField cf = g["cell"];
    std::vector<int> c = cf.as<std::vector<int>>();
    if (c.size() != 2) cf.fail("expected [row, col]");
    if (m.isWall(c[0], c[1])) cf.fail("cell is a wall or outside the layout");
    auto xy = m.cellCenter(c[0], c[1]);
    p.x = xy.first + g.get<double>("dx", 0.0) * m.cell;
    p.y = xy.second + g.get<double>("dy", 0.0) * m.cell;
    p.yaw = g.get<double>("yaw_deg", 0.0) * kDeg;
  };
  core::YamlField goals = root["goals"];
  for (size_t i = 0; i < goals.size(); ++i) {
    core::Goal g;
    g.name = goals[i]["name"].as<std::string>();
    cellPose(goals[i], g.state.pose);
    w.goals.push_back(g);
  }
  cellPose(root["start"], w.start);
}


std::array<double, 3> vec3(const core::YamlField& f) {
  std::vector<double> v = f.as<std::vector<double>>();
  if (v.size() != 3) f.fail("expected [x, y, z]");
  for (double x : v)
    if (!std::isfinite(x)) f.fail("values must be finite");
  return {v[0], v[1], v[2]};
}

void parseKitchen(const core::YamlField& root, WorldSpec& w) {
  core::YamlField f = root["kitchen"];
  KitchenSpec& k = w.kitchen;
  // URDF paths are relative to the world file.
  const std::filesystem::path dir = std::filesystem::path(root.file()).parent_path();
  auto urdfPath = [&](const std::string& key) {
    std::filesystem::path p = f[key].as<std::string>();
    if (p.is_relative()) p = dir / p;
    if (!std::filesystem::is_regular_file(p)) f[key].fail("no such file: " + p.string());
    return p.string();
  };
  k.arm_urdf = urdfPath("arm_urdf");
  k.scene_urdf = urdfPath("scene_urdf");
  k.base_link = f.get<std::string>("base_link", k.base_link);
  k.tip_link = f.get<std::string>("tip_link", k.tip_link);
  k.finger_joints = f.get<std::vector<std::string>>("finger_joints", {});
  core::YamlField base = f["base"];
  k.base_xyz = vec3(base["xyz"]);
  k.base_yaw = base.get<double>("yaw_deg", 0.0) * kDeg;
  k.home = f["home"].as<std::vector<double>>();
  if (k.home.empty()) f["home"].fail("expected the chain's joint values at reset");

  core::YamlField c = f["control"];
  k.timestep = positive(c, "timestep", k.timestep);
  if (k.timestep > 0.02) c["timestep"].fail("expected at most 0.02 s");
  k.frame_skip = c.get<int>("frame_skip", k.frame_skip);
  if (k.frame_skip < 1 || k.frame_skip > 1000) c["frame_skip"].fail("expected 1..1000");
  k.action_repeat = c.get<int>("action_repeat", k.action_repeat);
  if (k.action_repeat < 1 || k.action_repeat > 100) c["action_repeat"].fail("expected 1..100");
  k.solver_iterations = c.get<int>("solver_iterations", k.solver_iterations);
  if (k.solver_iterations < 1 || k.solver_iterations > 1000) c["solver_iterations"].fail("expected 1..1000");
  k.position_step = positive(c, "position_step", k.position_step);
  k.rotation_step = positive(c, "rotation_step", k.rotation_step);
  k.ik_damping = positive(c, "ik_damping", k.ik_damping);
  k.nullspace_gain = c.get<double>("nullspace_gain", k.nullspace_gain);
  if (k.nullspace_gain < 0) c["nullspace_gain"].fail("expected >= 0");
  k.joint_gain = positive(c, "joint_gain", k.joint_gain);
  core::YamlField ws = c["workspace"];
  if (!ws.isSequence() || ws.size() != 2) ws.fail("expected [[xmin, ymin, zmin], [xmax, ymax, zmax]]");
  auto lo = vec3(ws[0]), hi = vec3(ws[1]);
  for (int i = 0; i < 3; ++i)
    if (!(lo[i] < hi[i])) ws.fail("each min must be below its max");
  k.workspace = {lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]};

  core::YamlField cam = f["camera"];
  k.camera_eye = vec3(cam["eye"]);
  k.camera_target = vec3(cam["target"]);
  k.camera_fov_deg = positive(cam, "fov_deg", k.camera_fov_deg);
  if (k.camera_fov_deg >= 170) cam["fov_deg"].fail("expected below 170 degrees");
  if (f.has("sky")) k.sky = parseColor(f["sky"]);
  k.reset_each_episode = f.get<bool>("reset_each_episode", k.reset_each_episode);

  core::YamlField objs = f["objects"];
  if (!objs.isSequence() || objs.size() == 0) objs.fail("expected a list of objects");
  std::set<std::string> names;
  for (size_t i = 0; i < objs.size(); ++i) {
    core::YamlField o = objs[i];
    KitchenObject ob;
    ob.name = o["name"].as<std::string>();
    if (!names.insert(ob.name).second) o["name"].fail("duplicate object name");
    ob.joint = o["joint"].as<std::string>();
    int rules = 0;
    for (const char* key : {"threshold", "tolerance", "xy_distance"})
      if (o.has(key)) ++rules;
    if (rules != 1) o.fail("expected exactly one of threshold, tolerance, xy_distance");
    if (o.has("threshold")) {
      ob.rule = KitchenRule::Threshold;
      ob.value = o["threshold"].as<double>();
      if (!std::isfinite(ob.value)) o["threshold"].fail("expected a finite number");
    } else if (o.has("tolerance")) {
      ob.rule = KitchenRule::Tolerance;
      ob.value = positive(o, "tolerance", 1.0);
    } else {
      ob.rule = KitchenRule::XyDistance;
      ob.value = positive(o, "xy_distance", 1.0);
    }
    if (o.has("indicator")) {
      if (ob.rule != KitchenRule::Threshold) o["indicator"].fail("an indicator needs a threshold object");
      ob.indicator_link = o["indicator"]["link"].as<std::string>();
      ob.indicator_color = parseColor(o["indicator"]["color"]);
    }
    k.objects.push_back(ob);
  }

  core::YamlField goals = root["goals"];
  std::set<std::string> goal_names;
  for (size_t i = 0; i < goals.size(); ++i) {
    core::YamlField g = goals[i];
    core::Goal goal;
    goal.name = g["name"].as<std::string>();
    if (!goal_names.insert(goal.name).second) g["name"].fail("duplicate goal name");
    KitchenGoalSpec gs;
    core::YamlField set = g["set"];
    if (!set.isMap() || set.keys().empty()) set.fail("expected a map {object: goal value}");
    for (const std::string& key : set.keys()) {
      auto it = std::find_if(k.objects.begin(), k.objects.end(), [&](const KitchenObject& o) { return o.name == key; });
      if (it == k.objects.end()) set[key].fail("unknown object '" + key + "' (not in kitchen.objects)");
      std::vector<double> v;
      if (set[key].isSequence()) v = set[key].as<std::vector<double>>();
      else v.push_back(set[key].as<double>());
      const size_t want = it->rule == KitchenRule::XyDistance ? 2 : 1;
      if (v.size() != want) set[key].fail("expected " + std::string(want == 2 ? "[x, y]" : "one number"));
      for (double x : v)
        if (!std::isfinite(x)) set[key].fail("values must be finite");
      gs.set.push_back({static_cast<int>(it - k.objects.begin()), v});
    }
    if (g.has("arm_target")) {
      gs.has_arm_target = true;
      gs.arm_target = vec3(g["arm_target"]);
    }
    w.goals.push_back(goal);
    k.goals.push_back(gs);
  }
}

WorldSpec parseRoot(const core::YamlField& root) {
  WorldSpec w;
  w.file = root.file();
  w.name = root["name"].as<std::string>();
  std::string type = root["type"].as<std::string>();
  if (type == "rooms") w.type = WorldType::Rooms;
  else if (type == "maze") w.type = WorldType::Maze;
  else if (type == "kitchen") w.type = WorldType::Kitchen;
  else root["type"].fail("expected one of rooms, maze, kitchen");

  w.episode_length = root["episode_length"].as<int>();
  if (w.episode_length < 1) root["episode_length"].fail("expected a positive integer");
  core::YamlField ev = root["evaluation"];
  w.goal_step_limit = ev["step_limit"].as<int>();
  if (w.goal_step_limit < 1) ev["step_limit"].fail("expected a positive integer");
  w.goal_trials = ev.get<int>("trials", 3);
  if (w.goal_trials < 1) ev["trials"].fail("expected a positive integer");
  w.supersample = root.get<int>("supersample", w.supersample);
  if (w.supersample < 1 || w.supersample > 8) root["supersample"].fail("expected an integer in 1..8");
  if (w.type == WorldType::Kitchen) {
    // Success is per object (kitchen.objects); the agent's start is the arm's home pose.
    parseKitchen(root, w);
    if (root["goals"].size() == 0) root["goals"].fail("expected at least one goal");
    return w;
  }
  core::YamlField s = root["success"];
  w.success.position_l1 = s["position_l1"].as<double>();
  if (!(w.success.position_l1 > 0)) s["position_l1"].fail("expected a positive number");
  w.success.heading_deg = s.get<double>("heading_deg", -1.0);

  if (w.type == WorldType::Rooms) parseRooms(root, w);
  else parseMaze(root, w);

  if (root["goals"].size() == 0) root["goals"].fail("expected at least one goal");
  double radius = w.type == WorldType::Rooms ? w.rooms.agent_radius : w.maze.ball_radius;
  std::set<std::string> names;
  for (size_t i = 0; i < w.goals.size(); ++i) {
    const core::Pose2& p = w.goals[i].state.pose;
    if (!isFree(w, p.x, p.y, radius))
      root["goals"][i].fail("goal inside a wall or outside the world (x=" + std::to_string(p.x) +
                            ", y=" + std::to_string(p.y) + ")");
    if (!names.insert(w.goals[i].name).second) root["goals"][i]["name"].fail("duplicate goal name");
  }
  if (!isFree(w, w.start.x, w.start.y, radius)) root["start"].fail("start inside a wall or outside the world");
  return w;
}

}  // namespace

namespace {

// `over`'s maps merged into `base`'s, key by key; any other value of `over` replaces `base`'s.
YAML::Node mergeOver(const YAML::Node& base, const YAML::Node& over) {
  if (!base.IsMap() || !over.IsMap()) return YAML::Clone(over);
  YAML::Node out = YAML::Clone(base);
  for (const auto& kv : over) {
    const std::string key = kv.first.as<std::string>();
    out[key] = out[key] ? mergeOver(out[key], kv.second) : YAML::Clone(kv.second);
  }
  return out;
}

// The file with its `base:` chain merged under it (a base is a world name beside the file or a path).
YAML::Node loadMerged(const std::string& path, int depth) {
  core::YamlField f = core::YamlField::loadFile(path);
  if (!f.isMap() || !f.has("base")) return f.node();
  if (depth >= 8) f["base"].fail("more than 8 bases in a chain (a cycle?)");
  const std::string name = f["base"].as<std::string>();
  std::filesystem::path b(name);
  if (b.extension() != ".yaml") b += ".yaml";
  if (b.is_relative()) b = std::filesystem::path(path).parent_path() / b;
  if (!std::filesystem::exists(b)) f["base"].fail("no world file " + b.string());
  YAML::Node over = YAML::Clone(f.node());
  over.remove("base");
  return mergeOver(loadMerged(b.string(), depth + 1), over);
}

}  // namespace

WorldSpec WorldSpec::load(const std::string& path) { return parseRoot(core::YamlField(loadMerged(path, 0), path, "")); }

WorldSpec WorldSpec::parse(const std::string& yaml_text, const std::string& name) {
  return parseRoot(core::YamlField::parse(yaml_text, name));
}

std::array<double, 4> worldBounds(const WorldSpec& w) {
  if (w.type == WorldType::Kitchen) {
    const auto& ws = w.kitchen.workspace;
    return {ws[0], ws[1], ws[3], ws[4]};
  }
  if (w.type == WorldType::Rooms) {
    const RoomsSpec& r = w.rooms;
    return {0.0, 0.0, (r.cols - 1) * r.cell + r.room_size, (r.rows - 1) * r.cell + r.room_size};
  }
  return {0.0, 0.0, w.maze.cols() * w.maze.cell, w.maze.rows() * w.maze.cell};
}

std::vector<SceneBox> wallBoxes(const WorldSpec& w) {
  std::vector<SceneBox> out;
  if (w.type == WorldType::Kitchen) return out;  // the kitchen's geometry lives in its URDFs
  if (w.type == WorldType::Rooms) {
    const RoomsSpec& r = w.rooms;
    const double t = r.cell - r.room_size, h = 1.0;
    auto b = worldBounds(w);
    const Color c = r.wall_color;
    out.push_back(box(-t, -t, 0, 0, b[3] + t, h, c, BoxKind::Wall));
    out.push_back(box(b[2], -t, 0, b[2] + t, b[3] + t, h, c, BoxKind::Wall));
    out.push_back(box(0, -t, 0, b[2], 0, h, c, BoxKind::Wall));
    out.push_back(box(0, b[3], 0, b[2], b[3] + t, h, c, BoxKind::Wall));
    const double half_room = r.room_size / 2, half_door = r.door_width / 2;
    // Vertical separators between columns j and j+1, gaps at horizontal connections.
    for (int j = 0; j + 1 < r.cols; ++j) {
      double x0 = j * r.cell + r.room_size, x1 = (j + 1) * r.cell;
      std::vector<std::pair<double, double>> gaps;
      for (auto& cn : r.connections)
        if (cn.second == cn.first + 1 && cn.first % r.cols == j) {
          double yc = (cn.first / r.cols) * r.cell + half_room;
          gaps.push_back({yc - half_door, yc + half_door});
        }
      for (auto& seg : subtractGaps(0, b[3], gaps))
        out.push_back(box(x0, seg.first, 0, x1, seg.second, h, c, BoxKind::Wall));
    }
    // Horizontal separators between rows i and i+1, gaps at vertical connections.
    for (int i = 0; i + 1 < r.rows; ++i) {
      double y0 = i * r.cell + r.room_size, y1 = (i + 1) * r.cell;
      std::vector<std::pair<double, double>> gaps;
      for (auto& cn : r.connections)
        if (cn.second == cn.first + r.cols && cn.first / r.cols == i) {
          double xc = (cn.first % r.cols) * r.cell + half_room;
          gaps.push_back({xc - half_door, xc + half_door});
        }
      for (auto& seg : subtractGaps(0, b[2], gaps))
        out.push_back(box(seg.first, y0, 0, seg.second, y1, h, c, BoxKind::Wall));
    }
  } else {
    const MazeSpec& m = w.maze;
    for (int rr = 0; rr < m.rows(); ++rr)
      for (int cc = 0; cc < m.cols(); ++cc)
        if (m.isWall(rr, cc)) {
          double x0 = cc * m.cell, y0 = (m.rows() - 1 - rr) * m.cell;
          out.push_back(box(x0, y0, 0, x0 + m.cell, y0 + m.cell, m.wall_height,
                            m.wall_colors[m.region(rr, cc)], BoxKind::Wall));
        }
  }
  return out;
}

std::vector<SceneBox> sceneBoxes(const WorldSpec& w) {
  std::vector<SceneBox> out;
  if (w.type == WorldType::Kitchen) return out;  // the kitchen's geometry lives in its URDFs
  if (w.type == WorldType::Rooms) {
    const RoomsSpec& r = w.rooms;
    for (int k = 0; k < r.rows * r.cols; ++k) {
      auto o = r.roomOrigin(k);
      out.push_back(box(o.first, o.second, -0.02, o.first + r.room_size, o.second + r.room_size, 0,
                        r.floor_colors[k], BoxKind::Floor));
      for (int q = 0; q < 9; ++q) {
        // The official layout: centres 0.16 of a cell in from the room's corner, a third of a cell apart.
        double cx = o.first + r.cell * (0.16 + (q % 3) / 3.0);
        double cy = o.second + r.cell * (0.16 + (q / 3) / 3.0);
        double hb = r.box_size / 2;
        out.push_back(box(cx - hb, cy - hb, 0, cx + hb, cy + hb, 0.5, r.box_colors[k][q],
                          BoxKind::Decoration));
      }
    }
    // Door openings get their own floor.
    const double half_room = r.room_size / 2, half_door = r.door_width / 2;
    for (auto& cn : r.connections) {
      auto o = r.roomOrigin(cn.first);
      if (cn.second == cn.first + 1)
        out.push_back(box(o.first + r.room_size, o.second + half_room - half_door, -0.02,
                          o.first + r.cell, o.second + half_room + half_door, 0, r.door_color,
                          BoxKind::Floor));
      else
        out.push_back(box(o.first + half_room - half_door, o.second + r.room_size, -0.02,
                          o.first + half_room + half_door, o.second + r.cell, 0, r.door_color,
                          BoxKind::Floor));
    }
  } else {
    const MazeSpec& m = w.maze;
    for (int rr = 0; rr < m.rows(); ++rr)
      for (int cc = 0; cc < m.cols(); ++cc)
        if (!m.isWall(rr, cc)) {
          double x0 = cc * m.cell, y0 = (m.rows() - 1 - rr) * m.cell;
          out.push_back(box(x0, y0, -0.02, x0 + m.cell, y0 + m.cell, 0,
                            m.floor_colors[m.region(rr, cc)], BoxKind::Floor));
        }
  }
  auto walls = wallBoxes(w);
  out.insert(out.end(), walls.begin(), walls.end());
  return out;
}

bool isFree(const WorldSpec& w, double x, double y, double radius) {
  if (!std::isfinite(x) || !std::isfinite(y)) return false;
  auto b = worldBounds(w);
  if (x - radius < b[0] || y - radius < b[1] || x + radius > b[2] || y + radius > b[3]) return false;
  for (const SceneBox& s : wallBoxes(w)) {
    double dx = std::max({s.min[0] - x, 0.0, x - s.max[0]});
    double dy = std::max({s.min[1] - y, 0.0, y - s.max[1]});
    if (dx * dx + dy * dy < radius * radius) return false;
  }
  return true;
}

}  // namespace drs::sim

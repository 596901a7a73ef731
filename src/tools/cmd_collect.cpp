// drs collect: random-action experience from a world into a replay directory.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "args.hpp"
#include "dr_strategy/core/collect.hpp"
#include "dr_strategy/core/image.hpp"
#include "dr_strategy/core/progress.hpp"
#include "dr_strategy/sim/envs.hpp"
#include "dr_strategy/sim/make_env.hpp"
#include "dr_strategy/sim/map.hpp"

namespace drs::tool {

void writeVisited(const sim::WorldEnv& env, const std::vector<core::Pose2>& visited, const std::string& dir) {
  sim::WorldMap map = sim::renderMap(env.spec(), 768, true);
  const std::uint8_t ink[3] = {10, 10, 10};
  for (const auto& p : visited) core::drawDisc(map.image, map.px(p.x), map.py(p.y), 1.0, ink);
  const std::string path = (std::filesystem::path(dir) / "visited.png").string();
  core::savePng(map.image, path);
  std::ostringstream rooms;
  if (env.spec().type == sim::WorldType::Rooms) {
    const auto& r = env.spec().rooms;
    std::vector<std::uint64_t> count(static_cast<std::size_t>(r.rows * r.cols), 0);
    for (const auto& p : visited) {
      const int col = static_cast<int>(p.x / r.cell), row = static_cast<int>(p.y / r.cell);
      if (row >= 0 && row < r.rows && col >= 0 && col < r.cols) ++count[static_cast<std::size_t>(row * r.cols + col)];
    }
    int reached = 0;
    rooms << "; steps per room:";
    for (std::size_t i = 0; i < count.size(); ++i) {
      reached += count[i] > 0;
      rooms << " " << i << ":" << count[i];
    }
    rooms << " (" << reached << " of " << count.size() << " rooms reached)";
  }
  std::cout << "visited positions: " << path << rooms.str() << std::endl;
}

int cmdCollect(const std::vector<std::string>& args) {
  const std::string usage =
      "usage: drs collect --world W --steps N --out DIR [--image-size S] [--seed K] [--repeat R]\n"
      "                   [--chunk C]\n"
      "Random actions (uniform in [-1, 1], each held for R steps) into replay chunks in DIR;\n"
      "appends to existing chunks. Default image size 64 (use 32 for the cpu preset). Each\n"
      "step's ground-truth pose is kept beside it (diagnostics only). Rooms and mazes: writes\n"
      "DIR/visited.png, the map with every visited position, and prints the rooms reached.";
  const tool::Args a(args, {"world", "steps", "out", "image-size", "seed", "repeat", "chunk"}, {}, usage);
  const std::string world = a.str("world");
  const long long steps = a.integer("steps", -1);
  if (steps < 1) a.fail("--steps: expected a positive integer");
  const std::string out_dir = a.str("out");
  sim::EnvOptions eo;
  eo.image_size = static_cast<int>(a.integer("image-size", 64));
  const auto seed = static_cast<std::uint64_t>(a.integer("seed", 0));
  const int repeat = static_cast<int>(a.integer("repeat", 1));
  if (repeat < 1) a.fail("--repeat: expected >= 1");
  auto env = sim::makeEnv(world, eo);

  core::CollectOptions co;
  co.steps = static_cast<std::uint64_t>(steps);
  co.seed = seed;
  co.repeat = repeat;
  co.chunk = static_cast<std::uint64_t>(std::max<long long>(1, a.integer("chunk", 1000)));
  core::Progress progress("collect", co.steps, std::cout);
  const std::vector<core::Pose2> visited = core::collectRandom(*env, co, out_dir, &progress);
  progress.update(static_cast<std::uint64_t>(steps), "", true);
  std::cout << "wrote " << steps << " steps of " << env->name() << " to " << out_dir << std::endl;
  if (auto* w = dynamic_cast<sim::WorldEnv*>(env.get()); w && w->spec().type != sim::WorldType::Kitchen)
    writeVisited(*w, visited, out_dir);
  return 0;
}

}  // namespace drs::tool

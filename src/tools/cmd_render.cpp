// drs render: goal images, a sheet of them and a full top-down map of a world, as PNG files.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
#include "dr_strategy/core/image.hpp"
#include "dr_strategy/sim/envs.hpp"
#include "dr_strategy/sim/make_env.hpp"
#include "dr_strategy/sim/map.hpp"

namespace drs::tool {


int cmdRender(const std::vector<std::string>& argv) {
  const tool::Args args(argv, {"world", "out", "size", "map-size"});
  const std::string out = args.str("out");
  sim::EnvOptions opt;
  opt.image_size = static_cast<int>(args.integer("size", 64));
  auto env = sim::makeEnv(args.str("world"), opt);
  auto* wenv = dynamic_cast<sim::WorldEnv*>(env.get());
  std::filesystem::create_directories(out);

  std::vector<core::Image> sheet;
  for (size_t i = 0; i < env->goals().size(); ++i) {
    const core::Goal& g = env->goals()[i];
    core::Image img = env->renderState(g.state);
    char name[256];
    std::snprintf(name, sizeof name, "%s/goal_%02zu_%s.png", out.c_str(), i, g.name.c_str());
    core::savePng(img, name);
    sheet.push_back(core::upscaleNearest(img, std::max(1, 256 / img.width)));
  }
  core::savePng(core::tile(sheet, 6, 4), out + "/goals.png");
  core::Image start = env->reset(0).image;
  core::savePng(core::upscaleNearest(start, std::max(1, 256 / start.width)), out + "/start_view.png");

  // Full top-down map with the start (green) and goals (red) marked; the kitchen has no map:
  // its third-person view at map size stands in.
  core::Image map_image;
  if (wenv->spec().type == sim::WorldType::Kitchen) {
    sim::EnvOptions big;
    big.image_size = static_cast<int>(std::min<long long>(1024, args.integer("map-size", 1024)));
    map_image = sim::makeEnv(args.str("world"), big)->reset(0).image;
  } else {
    map_image = sim::renderMap(wenv->spec(), static_cast<int>(args.integer("map-size", 1024))).image;
  }
  core::savePng(map_image, out + "/map.png");
  const int pw = map_image.width, ph = map_image.height;

  std::cout << "wrote " << env->goals().size() << " goal images, goals.png, start_view.png and map.png ("
            << pw << "x" << ph << ") to " << out << "\n";
  return 0;
}

}  // namespace drs::tool

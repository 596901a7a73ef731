#include "dr_strategy/sim/make_env.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "dr_strategy/core/error.hpp"
#include "dr_strategy/sim/envs.hpp"
#include "dr_strategy/sim/kitchen_env.hpp"

namespace drs::sim {

namespace fs = std::filesystem;

namespace {
std::string worldsDir() {
  if (const char* d = std::getenv("DRS_WORLDS_DIR")) return d;
  return DRS_WORLDS_DIR;
}
}  // namespace

std::string resolveWorldPath(const std::string& name_or_path) {
  if (name_or_path.empty()) throw core::ConfigError("world", "empty world name");
  if (fs::exists(name_or_path) && fs::is_regular_file(name_or_path)) return name_or_path;
  fs::path p = fs::path(worldsDir()) / (name_or_path + ".yaml");
  if (fs::exists(p)) return p.string();
  std::vector<std::string> known;
  if (fs::is_directory(worldsDir()))
    for (const auto& e : fs::directory_iterator(worldsDir()))
      if (e.path().extension() == ".yaml") known.push_back(e.path().stem().string());
  std::sort(known.begin(), known.end());
  std::string list;
  for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
  throw core::ConfigError("world '" + name_or_path + "'",
                    "unknown world (not a file, not in " + worldsDir() + "); known worlds: " + list);
}

std::unique_ptr<core::Env> makeEnv(const std::string& name_or_path, const EnvOptions& options) {
  WorldSpec spec = WorldSpec::load(resolveWorldPath(name_or_path));
  switch (spec.type) {
    case WorldType::Rooms: return std::make_unique<RoomsEnv>(std::move(spec), options.image_size);
    case WorldType::Maze: return std::make_unique<MazeEnv>(std::move(spec), options.image_size);
    case WorldType::Kitchen: return std::make_unique<KitchenEnv>(std::move(spec), options.image_size);
    default: throw core::ConfigError(spec.file, "world type not supported yet");
  }
}

}  // namespace drs::sim

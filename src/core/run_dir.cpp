#include "dr_strategy/core/run_dir.hpp"

#include <filesystem>
#include <sstream>

#include "dr_strategy/core/atomic_file.hpp"
#include "dr_strategy/core/error.hpp"
#include "dr_strategy/core/yaml_util.hpp"

namespace drs::core {

namespace fs = std::filesystem;

namespace {

std::uint64_t count(const YamlField& f, const std::string& key, double fallback) {
  const double v = f.get<double>(key, fallback);
  if (!(v >= 0)) f[key].fail("expected a count >= 0");
  return static_cast<std::uint64_t>(v);
}

std::string stateText(const RunState& s) {
  YAML::Emitter e;
  e << YAML::BeginMap << YAML::Key << "world" << YAML::Value << s.world << YAML::Key << "kind" << YAML::Value
    << s.kind << YAML::Key << "seed" << YAML::Value << s.seed << YAML::Key << "frames" << YAML::Value << s.frames
    << YAML::Key << "updates" << YAML::Value << s.updates << YAML::Key << "seconds" << YAML::Value << s.seconds;
  if (s.has_replay)
    e << YAML::Key << "replay_chunk" << YAML::Value << s.replay.chunk << YAML::Key << "replay_chunk_steps"
      << YAML::Value << s.replay.steps << YAML::Key << "replay_steps" << YAML::Value << s.replay_steps;
  if (s.update_target >= 0) e << YAML::Key << "update_target" << YAML::Value << s.update_target;
  if (!s.sources.empty()) e << YAML::Key << "sources" << YAML::Value << YAML::Flow << s.sources;
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace

void RunDirectory::create() const {
  if (dir_.empty()) throw InvalidInput("run directory: empty path");
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw DataError(dir_ + ": cannot create run directory: " + ec.message());
}

std::vector<std::string> RunDirectory::removeTemps(std::ostream& log) const {
  std::vector<std::string> removed;
  for (const std::string& d : {dir_, replayDir()}) {
    if (!fs::is_directory(d)) continue;
    for (const auto& e : fs::directory_iterator(d))
      if (e.is_regular_file() && e.path().extension() == ".tmp") {
        std::error_code ec;
        fs::remove(e.path(), ec);
        removed.push_back(e.path().string());
        log << "run directory: removed " << e.path().string()
            << " (left by a write that a kill interrupted; the file it was replacing is intact)" << std::endl;
      }
  }
  return removed;
}

bool RunDirectory::resumable() const {
  return fs::exists(checkpointPath()) && fs::exists(configPath()) && fs::exists(statePath());
}

RunState RunDirectory::readState() const {
  YamlField f = YamlField::loadFile(statePath());
  RunState s;
  s.world = f["world"].as<std::string>();
  s.kind = f["kind"].as<std::string>();
  s.seed = count(f, "seed", 0);
  s.frames = count(f, "frames", -1);  // required: -1 reports it missing
  s.updates = f.has("updates") ? static_cast<std::int64_t>(f["updates"].as<double>()) : -1;
  s.seconds = f.get<double>("seconds", 0.0);
  s.has_replay = f.has("replay_chunk");
  if (s.has_replay) {
    s.replay.chunk = count(f, "replay_chunk", 0);
    s.replay.steps = count(f, "replay_chunk_steps", 0);
    s.replay_steps = count(f, "replay_steps", 0);
  }
  s.update_target = f.has("update_target") ? static_cast<std::int64_t>(f["update_target"].as<double>()) : -1;
  if (f.has("sources")) s.sources = f["sources"].as<std::vector<std::string>>();
  return s;
}

RunState RunDirectory::resumeCheck(const RunState& wanted) const {
  RunState st = readState();
  if (st.world != wanted.world || st.kind != wanted.kind || st.seed != wanted.seed)
    throw ConfigError(dir_, "the run was started with world=" + st.world + " agent=" + st.kind + " seed=" +
                                std::to_string(st.seed) + "; resume it with the same options or use another --out");
  return st;
}

void RunDirectory::clearStale(std::ostream& log) const {
  int chunks = 0;
  if (fs::is_directory(replayDir()))
    for (const auto& e : fs::directory_iterator(replayDir())) {
      std::uint64_t k;
      if (ReplayBuffer::parseChunkName(e.path().filename().string(), &k)) {
        fs::remove(e.path());
        ++chunks;
      }
    }
  std::vector<std::string> files;
  for (const std::string& p : {statePath(), metricsPath()})
    if (fs::exists(p)) {
      fs::remove(p);
      files.push_back(fs::path(p).filename().string());
    }
  if (chunks || !files.empty()) {
    log << "run directory: " << dir_ << " holds no checkpoint; removed what a run that stopped before its first "
        << "checkpoint left (" << chunks << " replay chunks";
    for (const auto& f : files) log << ", " << f;
    log << ")" << std::endl;
  }
}

ReplayLoadReport RunDirectory::resumeReplay(ReplayBuffer& replay, const RunState& state) const {
  if (!fs::is_directory(replayDir())) {
    replay.setSaveDir(replayDir());
    return ReplayLoadReport{};
  }
  if (!state.has_replay) {
    ReplayLoadReport rep = replay.load(replayDir());
    replay.setSaveDir(replayDir());
    return rep;
  }
  ReplayLoadReport rep = replay.load(replayDir(), &state.replay);
  replay.resumeSaving(replayDir(), state.replay);
  return rep;
}

void RunDirectory::writeConfig(const std::string& text) const { atomicWriteText(configPath(), text); }

void RunDirectory::commit(RunState& state, ReplayBuffer* replay,
                          const std::function<void(const std::string&)>& save_checkpoint) const {
  if (replay) {
    state.replay = replay->flush();
    state.replay_steps = replay->end();
    state.has_replay = true;
  }
  save_checkpoint(checkpointPath());
  atomicWriteText(statePath(), stateText(state));
}

}  // namespace drs::core

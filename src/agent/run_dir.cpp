#include "dr_strategy/agent/run_dir.hpp"

#include <filesystem>
#include <sstream>

#include "dr_strategy/core/error.hpp"
#include "dr_strategy/learn/wm_tools.hpp"

namespace drs::agent {

namespace fs = std::filesystem;

namespace {

// The run config of a preset or a stored config with overrides. `defaults` fills fields a stored
// config lacks (see learn::loadRunConfig).
std::pair<learn::RunConfig, AgentConfig> loadConfigs(const std::string& preset,
                                                     const std::vector<std::string>& overrides,
                                                     const YAML::Node& defaults) {
  learn::RunConfig run = learn::loadRunConfig(preset, overrides, defaults);
  AgentConfig cfg;
  if (run.root["agent"]) cfg = parseAgent(core::YamlField(run.root["agent"], run.name, "agent"));
  return {run, cfg};
}

}  // namespace

std::pair<learn::RunConfig, AgentConfig> presetConfigs(const std::string& preset,
                                                       const std::vector<std::string>& overrides) {
  return loadConfigs(preset, overrides, YAML::Node());
}

std::pair<learn::RunConfig, AgentConfig> storedConfigs(const std::string& config_path,
                                                       const std::vector<std::string>& overrides) {
  // A field missing from the file parses as its default; filling it in with that default
  // changes nothing and lets an override reach it.
  YAML::Node defaults;
  defaults["agent"] = toYaml(AgentConfig{});
  return loadConfigs(config_path, overrides, defaults);
}

std::pair<learn::RunConfig, AgentConfig> runDirConfigs(const std::string& dir, const RunSpec& spec) {
  core::RunDirectory files(dir);
  if (!dir.empty() && files.resumable()) return storedConfigs(files.configPath(), spec.overrides);
  auto rc = presetConfigs(spec.preset, spec.overrides);
  applyKind(rc.second, spec.kind);
  rc.first.seed = spec.seed;
  return rc;
}

void buildRunRoutes(Agent& agent, const std::string& run_dir, std::ostream& log) {
  if (!agent.needsRoutes()) return;
  core::RunDirectory files(run_dir);
  if (!fs::is_directory(files.replayDir()))
    throw core::DataError(run_dir + ": agent.route.mode graph builds its routes from the run's replay, and " +
                    files.replayDir() + " is missing");
  learn::RunConfig run = storedConfigs(files.configPath()).first;
  core::ReplayBuffer replay = learn::loadReplayData(run, files.replayDir(), log);
  agent.buildRoutes(replay, log);
}

std::unique_ptr<Agent> loadRun(const std::string& run_dir, int threads, const std::vector<std::string>& overrides,
                               std::ostream* log) {
  for (const auto& o : overrides)
    if (o.rfind("agent.", 0) != 0)
      throw core::ConfigError(o, "a trained run takes overrides of agent.* fields only (its checkpoint fixes the rest)");
  core::RunDirectory files(run_dir);
  if (!fs::exists(files.configPath())) throw core::DataError(run_dir + ": no config.yaml (not a run directory?)");
  if (!fs::exists(files.checkpointPath())) throw core::DataError(run_dir + ": no checkpoint.pt yet");
  auto [run, cfg] = storedConfigs(files.configPath(), overrides);
  if (threads > 0) run.threads = threads;
  auto agent = std::make_unique<Agent>(run, cfg);
  agent->load(files.checkpointPath());
  std::ostringstream quiet;
  buildRunRoutes(*agent, run_dir, log ? *log : quiet);
  return agent;
}

RunDir::RunDir(const std::string& dir, std::ostream& log)
    : files_(dir), last_checkpoint_(std::chrono::steady_clock::now()) {
  files_.create();
  files_.removeTemps(log);
}

std::pair<learn::RunConfig, AgentConfig> RunDir::configs(const RunSpec& spec) const {
  return runDirConfigs(files_.dir(), spec);
}

core::RunState RunDir::start(const core::RunState* identity, Agent& agent, core::ReplayBuffer* replay, std::ostream& out) {
  core::RunState st;
  if (resuming()) {
    st = identity ? files_.resumeCheck(*identity) : files_.readState();
    agent.load(files_.checkpointPath());
    out << "resuming " << files_.dir() << " at frame " << st.frames << " (" << agent.updates() << " updates";
    if (st.updates >= 0 && st.updates != agent.updates())
      out << "; state.yaml was written for " << st.updates << " updates: killed between the two writes";
    if (replay) {
      core::ReplayLoadReport rep = files_.resumeReplay(*replay, st);
      out << ", " << rep.steps << " replay steps from " << rep.chunks_loaded << " chunks";
      if (rep.chunks_skipped) out << ", " << rep.chunks_skipped << " damaged chunks skipped";
      if (rep.steps_dropped) out << ", " << rep.steps_dropped << " steps written after the checkpoint dropped";
    }
    out << ")" << std::endl;
  } else {
    if (identity) st = *identity;
    st.frames = 0;
    st.updates = 0;
    files_.clearStale(out);
    if (replay) replay->setSaveDir(files_.replayDir());
  }
  files_.writeConfig(agent.configText());
  last_checkpoint_ = std::chrono::steady_clock::now();
  return st;
}

void RunDir::checkpoint(const Agent& agent, core::ReplayBuffer* replay, core::RunState& state) {
  state.updates = agent.updates();
  files_.commit(state, replay, [&](const std::string& path) { agent.save(path); });
  last_checkpoint_ = std::chrono::steady_clock::now();
}

bool RunDir::checkpointDue(double seconds) const {
  return seconds > 0 &&
         std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint_).count() >= seconds;
}

}  // namespace drs::agent

// drs fidelity: how faithfully a run's world model imagines, in world units.
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>

#include "args.hpp"
#include "commands.hpp"
#include "dr_strategy/agent/run_dir.hpp"
#include "dr_strategy/core/atomic_file.hpp"
#include "dr_strategy/core/image.hpp"
#include "dr_strategy/core/replay.hpp"
#include "dr_strategy/learn/wm_tools.hpp"

namespace drs::tool {

namespace fs = std::filesystem;

namespace {

// Loads a replay directory whole; throws DataError if it holds no chunks.
std::unique_ptr<core::ReplayBuffer> loadReplay(const std::string& dir) {
  core::ReplayConfig rc;
  if (!core::ReplayBuffer::probe(dir, &rc.image_size, &rc.action_dim, &rc.state_dim))
    throw core::DataError(dir + ": no replay chunks");
  rc.capacity = 1ull << 40;  // only what is on disk; memory grows with it
  rc.chunk = 1000;
  auto rb = std::make_unique<core::ReplayBuffer>(rc);
  rb->load(dir);
  return rb;
}

}  // namespace

int cmdFidelity(const std::vector<std::string>& args) {
  const std::string usage =
      "usage: drs fidelity --run RUN [--data DIR] [--probe-data DIR] [--out DIR] [--context 5]\n"
      "                    [--sequences 64] [--probe-states 80000] [--probe-k 5]\n"
      "                    [--probe knn|mlp] [--probe-steps 1500] [--probe-input deter|feat|embed|pixels]\n"
      "                    [--sample] [--threads T] [--set agent.a.b=v]...\n"
      "Observes --context frames of held-out sequences, imagines 1, 3, 5, 10, 15 steps under the\n"
      "recorded actions and reports image MSE (and copying the last frame), the pose error of the\n"
      "imagined latents in world units (a probe fitted on posterior latents of the probe data with\n"
      "their ground-truth poses: an MLP regressor, or k-NN; k = 0 is the probe's own error on the\n"
      "held-out posteriors, its floor) and the share of\n"
      "the true displacement reproduced, and where goal images' latents place them (a drs train run's\n"
      "agent.strategy encodes them; --set changes its agent options). RUN: a drs train or drs train-wm\n"
      "run. Held-out data:\n"
      "--data DIR (never trained on); default for a train-wm run its held-out tail, for a drs train\n"
      "run the newest 10% of its replay (trained on: say --data for a fair measure). Probe data:\n"
      "--probe-data DIR; default the run's training data (train-wm) or the rest of its replay.\n"
      "Writes OUT (default RUN/fidelity)/fidelity.json and fidelity.png.";
  const tool::Args a(args,
                     {"run", "data", "probe-data", "out", "context", "sequences", "probe-states", "probe-k",
                      "probe-input", "probe", "probe-steps", "threads", "set"},
                     {"sample"}, usage);
  const std::string run = a.str("run");
  if (!fs::is_directory(run)) throw core::InvalidInput("--run: no such directory: " + run);
  learn::FidelitySpec spec;
  spec.context = static_cast<int>(a.integer("context", spec.context));
  spec.sequences = static_cast<int>(a.integer("sequences", spec.sequences));
  spec.probe_states = static_cast<int>(a.integer("probe-states", spec.probe_states));
  spec.probe_k = static_cast<int>(a.integer("probe-k", spec.probe_k));
  spec.probe_steps = static_cast<int>(a.integer("probe-steps", spec.probe_steps));
  if (a.has("probe-input")) spec.probe_input = a.str("probe-input");
  if (a.has("probe")) spec.probe = a.str("probe");
  spec.sample = a.flag("sample");
  if (spec.context < 1 || spec.sequences < 1 || spec.probe_states < 1 || spec.probe_k < 1 || spec.probe_steps < 1)
    a.fail("--context, --sequences, --probe-states, --probe-k and --probe-steps must be >= 1");
  const int threads = static_cast<int>(a.integer("threads", 0));
  const std::string out = a.str("out", (fs::path(run) / "fidelity").string());

  const bool agent_run = fs::exists(fs::path(run) / "state.yaml");
  learn::TrainWmData wm_data;
  const bool wm_run = !agent_run && learn::readTrainWmData(run, &wm_data);
  if (!agent_run && !wm_run)
    throw core::InvalidInput(run + ": neither a drs train run (state.yaml) nor a drs train-wm run (train_wm.yaml)");
  if (!agent_run && a.has("set")) a.fail("--set changes a drs train run's agent options; " + run + " is a train-wm run");

  // The run's own data: its replay (drs train) or the data it trained on (train-wm).
  std::unique_ptr<core::ReplayBuffer> own, held_buf, probe_buf;
  const std::string own_dir = agent_run ? (fs::path(run) / "replay").string() : wm_data.data_dir;
  learn::ReplayRange held, probe;
  std::string held_what, probe_what;
  auto ownBuffer = [&]() -> core::ReplayBuffer& {
    if (!own) own = loadReplay(own_dir);
    return *own;
  };
  if (a.has("data")) {
    held_buf = loadReplay(a.str("data"));
    held = {held_buf.get(), held_buf->begin(), held_buf->end()};
    held_what = a.str("data") + " (all of it)";
  } else {
    core::ReplayBuffer& o = ownBuffer();
    const std::uint64_t cut = agent_run ? o.end() - o.size() / 10 : std::max(o.begin(), wm_data.holdout_begin);
    held = {&o, cut, o.end()};
    held_what = own_dir + (agent_run ? " (newest 10%, trained on)" : " (train-wm's held-out tail)");
  }
  if (a.has("probe-data")) {
    probe_buf = loadReplay(a.str("probe-data"));
    probe = {probe_buf.get(), probe_buf->begin(), probe_buf->end()};
    probe_what = a.str("probe-data");
  } else {
    core::ReplayBuffer& o = ownBuffer();
    const std::uint64_t cut = agent_run ? o.end() - o.size() / 10 : std::max(o.begin(), wm_data.holdout_begin);
    probe = {&o, o.begin(), cut};
    probe_what = own_dir + " (training part)";
  }
  std::cout << "fidelity of " << run << (agent_run ? " (drs train run)" : " (drs train-wm run)")
            << "\n  held out: " << held_what << ", " << held.end - held.begin << " steps\n  probe: " << probe_what
            << ", " << probe.end - probe.begin << " steps" << std::endl;

  learn::FidelityResult r;
  if (agent_run)
    r = agent::loadRun(run, threads, a.list("set"))->fidelity(probe, held, spec);
  else
    r = learn::wmRunFidelity(run, probe, held, spec, threads);
  if (!r.has_pose)
    std::cout << "  no ground-truth poses in the data (replay written before poses were kept, or no probe data):"
                 " image errors only" << std::endl;
  std::cout << r.sequences << " held-out sequences, context " << spec.context << ", probe of " << r.probe_states
            << " " << spec.probe_input << " latents ("
            << (spec.probe == "mlp" ? std::string("MLP") : "k-NN, k = " + std::to_string(spec.probe_k)) << "), "
            << (spec.sample ? "sampled" : "mode") << " prior\n"
            << learn::fidelityTable(r);
  fs::create_directories(out);
  core::atomicWriteText((fs::path(out) / "fidelity.json").string(),
                  learn::fidelityJson(r, {{"run", run}, {"held_out", held_what}, {"probe", probe_what},
                                          {"probe_input", spec.probe_input}}));
  core::savePng(learn::fidelityPlot(r, fs::path(run).filename().string()), (fs::path(out) / "fidelity.png").string());
  std::cout << "wrote " << out << "/fidelity.json and fidelity.png (charts; strip: pairs of rows true / model, "
            << "the first " << spec.context << " model frames reconstructed, the rest imagined)" << std::endl;
  return 0;
}

}  // namespace drs::tool

// drs train-wm: world-model training from a replay directory.
#include <iostream>

#include "commands.hpp"
#include "args.hpp"
#include "dr_strategy/core/stop_signals.hpp"
#include "dr_strategy/learn/wm_tools.hpp"

namespace drs::tool {

int cmdTrainWm(const std::vector<std::string>& args) {
  const std::string usage =
      "usage: drs train-wm --data DIR --out RUN [--preset cpu|paper|tiny|FILE] [--updates N]\n"
      "                    [--threads K] [--set section.field=value]...\n"
      "Trains the world model on DIR (from drs collect); resumes if RUN/checkpoint.pt exists\n"
      "(with its config.yaml). SIGINT / SIGTERM save a checkpoint before exiting.\n"
      "Writes RUN/config.yaml, RUN/checkpoint.pt, RUN/eval.yaml and RUN/openloop.png.";
  const tool::Args a(args, {"data", "out", "preset", "updates", "threads", "set"}, {}, usage);
  learn::TrainWmOptions o;
  o.data_dir = a.str("data");
  o.out_dir = a.str("out");
  o.preset = a.str("preset", "cpu");
  o.updates = static_cast<int>(a.integer("updates", 1000));
  o.threads = static_cast<int>(a.integer("threads", 0));
  o.overrides = a.list("set");
  if (o.updates < 1) a.fail("--updates: expected >= 1");
  // SIGINT / SIGTERM: checkpoint after the current update, then exit 128 + signal.
  core::StopSignals signals;
  o.stop = [] { return core::StopSignals::requested(); };
  const int rc = learn::trainWorldModel(o, std::cout);
  return core::StopSignals::requested() ? core::StopSignals::exitCode() : rc;
}

}  // namespace drs::tool

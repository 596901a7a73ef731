// drs bench wm: seconds per world-model update on synthetic data.
#include <iostream>

#include "commands.hpp"
#include "args.hpp"
#include "dr_strategy/learn/wm_tools.hpp"

namespace drs::tool {

int cmdBenchWm(const std::vector<std::string>& args) {
  const std::string usage =
      "usage: drs bench wm [--preset cpu|paper|tiny|FILE] [--updates N] [--warmup N] [--threads K]\n"
      "                    [--action-dim A] [--profile] [--trace FILE.json] [--set a.b=v]...\n"
      "Prints one line per timed update and ends with s_per_update=<median>.";
  const tool::Args a(args, {"preset", "updates", "warmup", "threads", "action-dim", "trace", "set"}, {"profile"},
                     usage);
  learn::BenchWmOptions o;
  o.preset = a.str("preset", "cpu");
  o.updates = static_cast<int>(a.integer("updates", 10));
  o.warmup = static_cast<int>(a.integer("warmup", 2));
  o.threads = static_cast<int>(a.integer("threads", 2));
  o.action_dim = static_cast<int>(a.integer("action-dim", 2));
  o.profile = a.flag("profile");
  if (a.has("trace")) o.trace = a.str("trace");
  o.overrides = a.list("set");
  if (o.updates < 1 || o.threads < 1 || o.action_dim < 1)
    a.fail("--updates, --threads and --action-dim must be >= 1");
  return learn::benchWorldModel(o, std::cout);
}

}  // namespace drs::tool

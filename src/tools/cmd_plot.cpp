// drs plot: the learning curves of one or more training runs (curves.png).
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
#include "dr_strategy/core/curves.hpp"
#include "dr_strategy/core/run_dir.hpp"

namespace drs::tool {

int cmdPlot(const std::vector<std::string>& argv) {
  const tool::Args args(argv, {"run", "out"});
  const std::vector<std::string> dirs = args.list("run");
  if (dirs.empty()) args.fail("missing required option --run");
  std::vector<core::RunCurves> runs;
  for (const std::string& d : dirs) {
    runs.push_back(core::loadCurves(d));
    std::cout << d << ": " << runs.back().evals.size() << " evaluations, " << runs.back().fidelity.size()
              << " fidelity points\n";
  }
  const std::string out = args.str("out", core::RunDirectory(dirs.front()).curvesPath());
  core::writeCurves(runs, out);
  std::cout << "wrote " << out << "\n";
  return 0;
}

}  // namespace drs::tool

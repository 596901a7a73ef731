#pragma once
// Subcommands of the drs tool. Each takes the arguments after its name and returns the exit code.
#include <string>
#include <vector>

namespace drs {

/// drs render --world W --out DIR [--size 64] [--map-size 1024]
int cmdRender(const std::vector<std::string>& args);
/// drs bench sim --world W [--steps N] [--size 64] [--seed S]
int cmdBenchSim(const std::vector<std::string>& args);
/// drs replay --data DIR [--length 16] [--samples 1000] [--seed 0]
int cmdReplay(const std::vector<std::string>& args);
/// drs plot --run RUN [--run RUN2]... [--out PNG]
int cmdPlot(const std::vector<std::string>& args);

}  // namespace drs

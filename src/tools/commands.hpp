#pragma once
// Subcommands of the drs tool (drs.cpp lists them with their usage). Each takes the arguments
// after its name and returns the exit code.
#include <string>
#include <vector>

namespace drs::core {
struct Pose2;
}
namespace drs::sim {
class WorldEnv;
}

namespace drs::tool {

/// Writes DIR/visited.png, the world's map with a dot per visited position, and prints the path
/// and, for rooms, the steps per room and the rooms reached (drs collect, drs replay --world).
void writeVisited(const sim::WorldEnv& env, const std::vector<core::Pose2>& visited, const std::string& dir);

// core + sim
/// drs render --world W --out DIR [--size 64] [--map-size 1024]
int cmdRender(const std::vector<std::string>& args);
/// drs bench sim --world W [--steps N] [--size 64] [--seed S]
int cmdBenchSim(const std::vector<std::string>& args);
/// drs replay --data DIR [--length 16] [--samples 1000] [--seed 0] [--world W [--out DIR]]
int cmdReplay(const std::vector<std::string>& args);
/// drs plot --run RUN [--run RUN2]... [--out PNG]
int cmdPlot(const std::vector<std::string>& args);

// learn (collect needs only core + sim)
/// drs collect --world W --steps N --out DIR [--image-size S] [--seed K] [--repeat R] [--chunk C]
int cmdCollect(const std::vector<std::string>& args);
/// drs train-wm --data DIR --out RUN [--preset P] [--updates N] [--threads K] [--set a.b=v]...
int cmdTrainWm(const std::vector<std::string>& args);
/// drs bench wm [--preset P] [--updates N] [--warmup N] [--threads K] [--profile] [--trace F]
int cmdBenchWm(const std::vector<std::string>& args);

// agent
/// drs train --world W --preset P --agent K --frames N --seed S --out RUN [--threads T] [--set a.b=v]...
int cmdTrain(const std::vector<std::string>& args);
/// drs eval --run RUN [--world W] [--trials N] [--starts world|near:R] [--steps N] [--out DIR] [--threads T]
int cmdEval(const std::vector<std::string>& args);
/// drs train-achiever --wm WM_RUN --out RUN [--data DIR] [--world W] [--updates N] [--eval-every N] ...
int cmdTrainAchiever(const std::vector<std::string>& args);
/// drs fidelity --run RUN [--data DIR] [--probe-data DIR] [--out DIR] ...
int cmdFidelity(const std::vector<std::string>& args);
/// drs config [--run RUN] [--preset P] [--set a.b=v]... [--sets "a.b=v c.d=w"] [--get a.b.c]
int cmdConfig(const std::vector<std::string>& args);
/// drs bench agent [--preset P] [--updates N] [--warmup N] [--threads T] [--set a.b=v]...
int cmdBenchAgent(const std::vector<std::string>& args);

}  // namespace drs::tool

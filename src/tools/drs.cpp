// drs: the ROS-free command-line tool over the same classes the nodes use.
#include <cstring>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "args.hpp"
#include "commands.hpp"
#include "dr_strategy/core/process.hpp"

namespace {

const char* kUsage = R"(usage: drs COMMAND [options]

  render --world W --out DIR [--size 64] [--map-size 1024]
        save every goal image, a sheet of them, the start view and a full top-down map as PNGs
  bench sim --world W [--steps 20000] [--size 64] [--seed 0]
        random-policy steps per second with rendering, one thread; last line steps_per_s=<n>
  replay --data DIR [--length 16] [--samples 1000] [--seed 0] [--world W [--out DIR]]
        the streams a replay directory holds (one per sender of experience), and a check of
        sampled sequences: how many cross streams and the largest move within one (poses);
        with --world, OUT/visited.png (default DIR) and the steps per room: the coverage
  plot --run RUN [--run RUN2]... [--out PNG]
        learning curves of training runs (success at 0.1 / 0.5 / 1.0, closest approach,
        highway arrival, imagined pose error) against frames and wall minutes; default
        RUN/curves.png (drs train keeps it up to date as it goes)
  collect --world W --steps N --out DIR [--image-size 64] [--seed 0] [--repeat 1]
        random-action experience into replay chunks (appends to DIR)
  train-wm --data DIR --out RUN [--preset cpu] [--updates 1000] [--set a.b=v]...
        train (or resume) a world model; open-loop eval and PNG strip at the end
  bench wm [--preset cpu] [--updates 10] [--threads 2] [--profile]
        seconds per world-model update on synthetic data; last line s_per_update=<median>
  train --world W --out RUN [--preset cpu] [--agent drstrategy] [--frames 100000] [--seed 0]
        [--threads T] [--set a.b=v]... [--no-eval]
        the paper's training loop (resumes RUN if it holds a checkpoint); evaluates at the end
        agents: drstrategy lexa lexa_explore no_strategic_explore no_strategic_achieve no_focused
  eval --run RUN [--world W] [--trials N] [--starts world|near:R] [--steps N] [--out DIR]
        [--threads T] [--seed S] [--goals NAME,...] [--set agent.a.b=v]...
        every goal of the world (or those named), trials each; per-goal table, eval.json, map.png,
        landmarks.png; near:R starts every trial R units from its goal, achiever only (RUN/eval_near_R);
        --seed S: other trials (starts, and the agent's draws from a stream per goal seeded with S;
        a goal's trials are the same with or without --goals)
  train-achiever --wm WM_RUN --out RUN [--data DIR] [--world four_rooms] [--updates 2000]
        [--eval-every 500] [--starts near:3|world] [--steps 200] [--trials 10] [--seed 0] [--threads T]
        [--set agent.a.b=v]...
        the achiever alone on a frozen world model (of a train-wm run, or of a train run with
        --data RUN/replay); near-start evaluations as it learns
        (world: from the world's start, still the achiever alone)
  fidelity --run RUN [--data DIR] [--probe-data DIR] [--out DIR] [--context 5] [--sample]
        imagination fidelity in world units (pose error, share of the true move, image MSE)
  config [--run RUN] [--preset P] [--set a.b=v]... [--sets WORDS] [--get a.b.c]
        the config a run uses, as RUN/config.yaml holds it, or one field of it: RUN's stored
        config; with --preset, RUN's if it can be resumed, else the preset's (as drs train);
        --sets: space-separated overrides in one argument (the launch files' set)
  bench agent [--preset cpu] [--updates 10] [--warmup 2] [--threads 2] [--set a.b=v]... [--trace F]
        seconds per full update (all modules) on synthetic data; last line s_per_update=<median>

Worlds are names of files in worlds/ (four_rooms, nine_rooms, spiral_nine_rooms,
twenty_five_rooms, maze_7x7, maze_15x15) or paths to world files.
)";

// Every subcommand ("bench X" is one name), in the order of the usage text.
struct Command {
  const char* name;
  int (*run)(const std::vector<std::string>&);
};
const Command kCommands[] = {
    {"render", drs::tool::cmdRender},
    {"bench sim", drs::tool::cmdBenchSim},
    {"replay", drs::tool::cmdReplay},
    {"plot", drs::tool::cmdPlot},
    {"collect", drs::tool::cmdCollect},
    {"train-wm", drs::tool::cmdTrainWm},
    {"bench wm", drs::tool::cmdBenchWm},
    {"train", drs::tool::cmdTrain},
    {"eval", drs::tool::cmdEval},
    {"train-achiever", drs::tool::cmdTrainAchiever},
    {"fidelity", drs::tool::cmdFidelity},
    {"config", drs::tool::cmdConfig},
    {"bench agent", drs::tool::cmdBenchAgent},
};

}  // namespace

int main(int argc, char** argv) {
  drs::core::preferPassiveOpenMp(argv);
  drs::core::keepFreedHeapMemory();  // no page faults from libtorch's per-update allocations
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "-h" || args[0] == "--help" || args[0] == "help") {
    std::cout << kUsage;
    return args.empty() ? 2 : 0;
  }
  std::string cmd = args[0];
  std::vector<std::string> rest(args.begin() + 1, args.end());
  if ((cmd == "bench") && !rest.empty()) {
    cmd += " " + rest[0];
    rest.erase(rest.begin());
  }
  try {
    for (const auto& c : kCommands)
      if (cmd == c.name) return c.run(rest);
    std::cerr << "drs: unknown command '" << cmd << "'\n\n" << kUsage;
    return 2;
  } catch (const drs::tool::HelpRequested& h) {
    std::cout << (h.usage.empty() ? kUsage : h.usage + "\n");
    return 0;
  } catch (const drs::tool::UsageError& e) {
    std::cerr << "drs " << cmd << ": " << e.what() << "\n\n" << (e.usage().empty() ? kUsage : e.usage() + "\n");
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "drs " << cmd << ": " << e.what() << "\n\n" << kUsage;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "drs " << cmd << ": error: " << e.what() << "\n";
    return 1;
  }
}

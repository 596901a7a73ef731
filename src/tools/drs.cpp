// drs: the ROS-free command-line tool over the same classes the nodes use.
#include <cstring>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "args.hpp"
#include "commands.hpp"
#include "commands_agent.hpp"
#include "commands_learn.hpp"
#include "dr_strategy/core/process.hpp"

namespace {

const char* kUsage = R"(usage: drs COMMAND [options]

  render --world W --out DIR [--size 64] [--map-size 1024]
        save every goal image, a sheet of them, the start view and a full top-down map as PNGs
  bench sim --world W [--steps 20000] [--size 64] [--seed 0]
        random-policy steps per second with rendering, one thread; last line steps_per_s=<n>
  replay --data DIR [--length 16] [--samples 1000] [--seed 0]
        the streams a replay directory holds (one per sender of experience), and a check of
        sampled sequences: how many cross streams and the largest move within one (poses)
  plot --run RUN [--run RUN2]... [--out PNG]
        learning curves of training runs (success at 0.1 / 0.5 / 1.0, closest approach,
        highway arrival, imagined pose error) against frames and wall minutes; default
        RUN/curves.png (drs train keeps it up to date as it goes)
)"
                     DRS_LEARN_USAGE
                     DRS_AGENT_USAGE
    R"(
Worlds are names of files in worlds/ (four_rooms, nine_rooms, spiral_nine_rooms,
twenty_five_rooms, maze_7x7, maze_15x15) or paths to world files.
)";

}  // namespace

int main(int argc, char** argv) {
  drs::preferPassiveOpenMp(argv);
  drs::keepFreedHeapMemory();  // no page faults from libtorch's per-update allocations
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
    if (cmd == "render") return drs::cmdRender(rest);
    if (cmd == "bench sim") return drs::cmdBenchSim(rest);
    if (cmd == "replay") return drs::cmdReplay(rest);
    if (cmd == "plot") return drs::cmdPlot(rest);
    if (int rc = -1; drs::dispatchLearn(cmd, rest, rc)) return rc;
    if (int rc = -1; drs::dispatchAgent(cmd, rest, rc)) return rc;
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

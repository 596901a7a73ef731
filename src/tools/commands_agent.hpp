#pragma once
// Subcommands of the drs tool provided with the agent layer.
#include <string>
#include <vector>

namespace drs {

/// drs train --world W --preset P --agent K --frames N --seed S --out RUN [--threads T] [--set a.b=v]...
int cmdTrain(const std::vector<std::string>& args);
/// drs eval --run RUN [--world W] [--trials N] [--starts world|near:R] [--steps N] [--out DIR] [--threads T]
int cmdEval(const std::vector<std::string>& args);
/// drs train-achiever --wm WM_RUN --out RUN [--data DIR] [--world W] [--updates N] [--eval-every N] ...
int cmdTrainAchiever(const std::vector<std::string>& args);
/// drs config [--run RUN] [--preset P] [--set a.b=v]... [--sets "a.b=v c.d=w"] [--get a.b.c]
int cmdConfig(const std::vector<std::string>& args);
/// drs bench agent [--preset P] [--updates N] [--warmup N] [--threads T] [--set a.b=v]...
int cmdBenchAgent(const std::vector<std::string>& args);

/// drs fidelity --run RUN [--data DIR] [--probe-data DIR] [--out DIR] ...
int cmdFidelity(const std::vector<std::string>& args);

/// Runs `cmd` if it is an agent command: sets rc, returns true.
inline bool dispatchAgent(const std::string& cmd, const std::vector<std::string>& args, int& rc) {
  if (cmd == "train") rc = cmdTrain(args);
  else if (cmd == "eval") rc = cmdEval(args);
  else if (cmd == "train-achiever") rc = cmdTrainAchiever(args);
  else if (cmd == "bench agent") rc = cmdBenchAgent(args);
  else if (cmd == "fidelity") rc = cmdFidelity(args);
  else if (cmd == "config") rc = cmdConfig(args);
  else return false;
  return true;
}

}  // namespace drs

/// Usage lines of the agent commands.
#define DRS_AGENT_USAGE                                                                              \
  "  train --world W --out RUN [--preset cpu] [--agent drstrategy] [--frames 100000] [--seed 0]\n" \
  "        [--threads T] [--set a.b=v]... [--no-eval]\n"                                           \
  "        the paper's training loop (resumes RUN if it holds a checkpoint); evaluates at the end\n" \
  "        agents: drstrategy lexa lexa_explore no_strategic_explore no_strategic_achieve no_focused\n" \
  "  eval --run RUN [--world W] [--trials N] [--starts world|near:R] [--steps N] [--out DIR]\n"  \
  "        [--threads T] [--seed S]\n"                                                              \
  "        every goal of the world, trials each; per-goal table, eval.json, map.png, landmarks.png;\n" \
  "        near:R starts every trial R units from its goal, achiever only (RUN/eval_near_R)\n"      \
  "  train-achiever --wm WM_RUN --out RUN [--data DIR] [--world four_rooms] [--updates 2000]\n"  \
  "        [--eval-every 500] [--starts near:3] [--steps 200] [--trials 1] [--seed 0] [--threads T]\n" \
  "        [--set agent.a.b=v]...\n"                                                               \
  "        the achiever alone on a frozen train-wm world model; near-start evaluations as it learns\n" \
  "  fidelity --run RUN [--data DIR] [--probe-data DIR] [--out DIR] [--context 5] [--sample]\n"   \
  "        imagination fidelity in world units (pose error, share of the true move, image MSE)\n" \
  "  config [--run RUN] [--preset P] [--set a.b=v]... [--sets WORDS] [--get a.b.c]\n"           \
  "        the config a run uses, as RUN/config.yaml holds it, or one field of it: RUN's stored\n"   \
  "        config; with --preset, RUN's if it can be resumed, else the preset's (as drs train);\n"   \
  "        --sets: space-separated overrides in one argument (the launch files' set)\n"            \
  "  bench agent [--preset cpu] [--updates 10] [--warmup 2] [--threads 2] [--set a.b=v]... [--trace F]\n" \
  "        seconds per full update (all modules) on synthetic data; last line s_per_update=<median>\n"

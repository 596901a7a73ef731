#include "dr_strategy/core/stop_signals.hpp"

#include <csignal>
#include <cstring>
#include <vector>

#include "dr_strategy/core/error.hpp"

namespace drs::core {

namespace {

volatile std::sig_atomic_t g_signal = 0;
bool g_installed = false;
std::vector<std::pair<int, struct sigaction>> g_previous;

extern "C" void onStopSignal(int sig) {
  if (g_signal != 0) {
    // Second signal: the default action (end now).
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  g_signal = sig;
}

}  // namespace

StopSignals::StopSignals(std::initializer_list<int> signals) {
  if (g_installed) throw InvalidInput("StopSignals: already installed");
  g_installed = true;
  g_signal = 0;
  for (int s : signals) {
    struct sigaction sa;
    std::memset(&sa, 0, sizeof sa);
    sa.sa_handler = onStopSignal;
    sa.sa_flags = SA_RESTART;  // a checkpoint being written (fsync, write) is not interrupted
    sigemptyset(&sa.sa_mask);
    struct sigaction old;
    sigaction(s, &sa, &old);
    g_previous.emplace_back(s, old);
  }
}

StopSignals::~StopSignals() {
  for (auto& [s, old] : g_previous) sigaction(s, &old, nullptr);
  g_previous.clear();
  g_installed = false;
}

bool StopSignals::requested() { return g_signal != 0; }

int StopSignals::signal() { return g_signal; }

const char* StopSignals::name() {
  switch (g_signal) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case 0: return "no signal";
    default: return "a signal";
  }
}

}  // namespace drs::core

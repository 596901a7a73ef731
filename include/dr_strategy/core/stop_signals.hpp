#pragma once
// SIGINT / SIGTERM as a request to stop: long loops poll it, save a checkpoint and return.
#include <csignal>
#include <initializer_list>

namespace drs::core {

/// While alive, the given signals (default SIGINT and SIGTERM) set a flag instead of ending the
/// process; a second one of them ends it at once (the default action), for a user who does not
/// want to wait for the checkpoint. One instance at a time; the previous handlers come back when
/// it is destroyed.
class StopSignals {
 public:
  /// Installs the handlers.
  explicit StopSignals(std::initializer_list<int> signals = {SIGINT, SIGTERM});
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  /// True once one of the signals arrived (async-signal-safe flag).
  static bool requested();
  /// The signal that arrived (0 if none).
  static int signal();
  /// The name of signal() ("SIGINT", "SIGTERM", ...).
  static const char* name();
  /// The conventional exit code after a stop by signal(): 128 + signal (130 for SIGINT).
  static int exitCode() { return 128 + signal(); }
};

}  // namespace drs::core

#pragma once
// A one-line progress report for long work: done/total, rate, ETA and free-form fields.
#include <chrono>
#include <cstdint>
#include <ostream>
#include <string>

namespace drs::core {

/// Prints "label 1200/5000 (24%) 310.2/s ETA 12s | extra" at most every `interval` seconds.
class Progress {
 public:
  /// `total` = 0 means unknown (no percentage or ETA).
  /// `start` = units already done before this process (a resumed run): shown, not counted in the rate.
  Progress(std::string label, std::uint64_t total, std::ostream& out, double interval_s = 2.0,
           std::uint64_t start = 0);
  /// Reports `done` units finished; prints if the interval has passed or `force` is set. The
  /// rate (and the ETA from it) is the recent one, smoothed over the last prints, so that a fast
  /// start (seed frames, a resumed count) does not inflate it.
  void update(std::uint64_t done, const std::string& extra = "", bool force = false);
  /// Seconds since construction.
  double elapsed() const;

 private:
  std::string label_;
  std::uint64_t total_;
  std::ostream& out_;
  double interval_;
  std::chrono::steady_clock::time_point start_, last_;
  bool printed_ = false;
  std::uint64_t start_done_ = 0, last_done_ = 0;
  double rate_ = 0.0;  ///< units/s: overall at the first print, then smoothed over intervals
  int intervals_ = 0;
};

}  // namespace drs::core

#include "dr_strategy/core/progress.hpp"

#include <algorithm>
#include <cstdio>

namespace drs::core {

Progress::Progress(std::string label, std::uint64_t total, std::ostream& out, double interval_s,
                   std::uint64_t start)
    : label_(std::move(label)), total_(total), out_(out), interval_(interval_s),
      start_(std::chrono::steady_clock::now()), last_(start_), start_done_(start), last_done_(start) {}

double Progress::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::update(std::uint64_t done, const std::string& extra, bool force) {
  auto now = std::chrono::steady_clock::now();
  const double dt = std::chrono::duration<double>(now - last_).count();
  if (!force && printed_ && dt < interval_) return;
  if (!printed_) {
    const double t = elapsed();
    rate_ = t > 0 && done > start_done_ ? (done - start_done_) / t : 0.0;
  } else if (dt > 0 && done >= last_done_) {
    const double recent = (done - last_done_) / dt;
    rate_ = intervals_++ > 0 ? 0.5 * rate_ + 0.5 * recent : recent;
  }
  last_ = now;
  last_done_ = done;
  printed_ = true;
  const double rate = rate_;
  char buf[256];
  if (total_ > 0) {
    double eta = rate > 0 ? (total_ - std::min(done, total_)) / rate : 0.0;
    std::snprintf(buf, sizeof buf, "%s %llu/%llu (%.0f%%) %.1f/s ETA %.0fs", label_.c_str(),
                  static_cast<unsigned long long>(done), static_cast<unsigned long long>(total_),
                  100.0 * done / total_, rate, eta);
  } else {
    std::snprintf(buf, sizeof buf, "%s %llu %.1f/s", label_.c_str(),
                  static_cast<unsigned long long>(done), rate);
  }
  out_ << buf;
  if (!extra.empty()) out_ << " | " << extra;
  out_ << std::endl;
}

}  // namespace drs::core

#include "dr_strategy/core/eval_report.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include <nlohmann/json.hpp>

#include "dr_strategy/core/atomic_file.hpp"
#include "dr_strategy/core/image.hpp"

namespace drs {

EvalReport::EvalReport(std::string world) : world_(std::move(world)) {}

const std::vector<double>& EvalReport::radii() {
  static const std::vector<double> r = {0.5, 1.0};
  return r;
}

void EvalReport::add(const std::string& name, const Pose2& goal, const TrialRecord& t) {
  if (goals_.empty() || goals_.back().name != name) {
    GoalResult g;
    g.name = name;
    g.pose = goal;
    g.within.assign(radii().size(), 0);
    goals_.push_back(g);
    closest_sum_.push_back(0);
    steps_sum_.push_back(0);
    arrivals_.push_back(0);
  }
  GoalResult& g = goals_.back();
  const size_t i = goals_.size() - 1;
  double closest = std::numeric_limits<double>::infinity();
  for (const WorldState& s : t.states)
    closest = std::min(closest, std::abs(s.pose.x - goal.x) + std::abs(s.pose.y - goal.y));
  for (size_t r = 0; r < radii().size(); ++r) g.within[r] += closest < radii()[r];
  closest_sum_[i] += closest;
  arrivals_[i] += t.highway_arrived;
  g.trials++;
  if (t.success) {
    g.successes++;
    steps_sum_[i] += t.steps;
  }
  g.mean_steps = g.successes ? steps_sum_[i] / g.successes : 0;
  g.highway_arrivals = static_cast<double>(arrivals_[i]) / g.trials;
  g.mean_closest = closest_sum_[i] / g.trials;
  trials_.push_back(t);
}

double EvalReport::successRate() const {
  int total = 0, wins = 0;
  for (const GoalResult& g : goals_) total += g.trials, wins += g.successes;
  return total ? static_cast<double>(wins) / total : 0;
}

double EvalReport::meanClosest() const {
  double m = 0;
  for (const GoalResult& g : goals_) m += g.mean_closest / goals_.size();
  return m;
}

namespace {
std::string withinText(const std::vector<int>& within, int trials) {
  std::string s;
  for (size_t r = 0; r < within.size(); ++r) {
    char b[48];
    std::snprintf(b, sizeof b, "%s%g: %d/%d", r ? ", " : "", EvalReport::radii()[r], within[r], trials);
    s += b;
  }
  return s;
}
}  // namespace

std::string EvalReport::goalLine(size_t i) const {
  const GoalResult& g = goals_.at(i);
  char line[200];
  std::snprintf(line, sizeof line, "  %-16s %d/%d  mean steps %6.1f  highway arrived %3.0f%%  closest %6.2f  within ",
                g.name.c_str(), g.successes, g.trials, g.mean_steps, 100 * g.highway_arrivals, g.mean_closest);
  return line + withinText(g.within, g.trials) + "\n";
}

std::string EvalReport::summaryLine() const {
  int total = 0, wins = 0;
  std::vector<int> within(radii().size(), 0);
  for (const GoalResult& g : goals_) {
    total += g.trials;
    wins += g.successes;
    for (size_t r = 0; r < within.size(); ++r) within[r] += g.within[r];
  }
  char line[160];
  std::snprintf(line, sizeof line, "  success rate %.1f%% (%d/%d), mean closest approach %.2f, within ",
                100 * successRate(), wins, total, meanClosest());
  return line + withinText(within, total) + "\n";
}

std::string EvalReport::json() const {
  using Json = nlohmann::ordered_json;
  Json j;
  j["world"] = world_;
  j["success_rate"] = successRate();
  j["mean_closest"] = meanClosest();
  j["radii"] = radii();
  Json goals = Json::array();
  int total = 0;
  std::vector<int> within(radii().size(), 0);
  for (const GoalResult& g : goals_) {
    Json x;
    x["name"] = g.name;
    x["trials"] = g.trials;
    x["successes"] = g.successes;
    x["mean_steps"] = g.mean_steps;
    x["highway_arrivals"] = g.highway_arrivals;
    x["mean_closest"] = g.mean_closest;
    x["within"] = g.within;
    goals.push_back(x);
    total += g.trials;
    for (size_t r = 0; r < within.size(); ++r) within[r] += g.within[r];
  }
  std::vector<double> share;
  for (int w : within) share.push_back(total ? static_cast<double>(w) / total : 0.0);
  j["within"] = share;
  j["goals"] = goals;
  return j.dump(2) + "\n";
}

void EvalReport::writeJson(const std::string& path) const { atomicWriteText(path, json()); }

void EvalReport::drawTrajectories(Image& map,
                                  const std::function<std::pair<double, double>(const Pose2&)>& to_pixel) const {
  const std::uint8_t hw[3] = {40, 120, 255}, ach[3] = {255, 150, 0}, ex[3] = {200, 200, 200};
  const std::uint8_t ok[3] = {0, 230, 0}, bad[3] = {230, 0, 0};
  for (const TrialRecord& t : trials_) {
    if (t.states.empty()) continue;
    for (size_t k = 1; k < t.states.size(); ++k) {
      const Phase ph = k < t.phases.size() ? t.phases[k] : Phase::Achiever;
      const std::uint8_t* c = ph == Phase::Highway ? hw : ph == Phase::Achiever ? ach : ex;
      const auto [x0, y0] = to_pixel(t.states[k - 1].pose);
      const auto [x1, y1] = to_pixel(t.states[k].pose);
      drawLine(map, x0, y0, x1, y1, c, 2);
    }
    const auto [x, y] = to_pixel(t.states.back().pose);
    drawDisc(map, x, y, 5, t.success ? ok : bad);
  }
}

}  // namespace drs

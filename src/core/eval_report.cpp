#include "dr_strategy/core/eval_report.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include <nlohmann/json.hpp>

#include "dr_strategy/core/atomic_file.hpp"
#include "dr_strategy/core/error.hpp"
#include "dr_strategy/core/image.hpp"

namespace drs::core {

double parseStarts(const std::string& s) {
  if (s == "world") return 0;
  double r = 0;
  size_t pos = 0;
  const bool prefix = s.rfind("near:", 0) == 0;
  try {
    if (prefix) r = std::stod(s.substr(5), &pos);
  } catch (const std::exception&) {
    pos = 0;
  }
  if (!prefix || pos == 0 || pos != s.size() - 5 || !(r > 0) || !std::isfinite(r))
    throw InvalidInput("starts '" + s + "': expected 'world' or 'near:R' with R > 0 world units");
  return r;
}

std::string startsText(double near_radius) {
  if (near_radius <= 0) return "world";
  char b[40];
  std::snprintf(b, sizeof b, "near:%g", near_radius);
  return b;
}

EvalReport::EvalReport(std::string world, std::string starts) : world_(std::move(world)), starts_(std::move(starts)) {}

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
    achiever_closest_sum_.push_back(0);
    handover_sum_.push_back(0);
    handovers_.push_back(0);
    placed_sum_.push_back(0);
    placements_.push_back(0);
  }
  GoalResult& g = goals_.back();
  const size_t i = goals_.size() - 1;
  auto l1 = [&](const WorldState& s) { return std::abs(s.pose.x - goal.x) + std::abs(s.pose.y - goal.y); };
  double closest = std::numeric_limits<double>::infinity();
  for (const WorldState& s : t.states) closest = std::min(closest, l1(s));
  for (size_t r = 0; r < radii().size(); ++r) g.within[r] += closest < radii()[r];
  closest_sum_[i] += closest;
  g.trials++;
  // A highway that finds itself at the goal's landmark hands over at step 0: a highway trial
  // that arrived, not an achiever-only one.
  g.highway_trials += t.switch_step != 0 || t.highway_arrived;
  g.arrived += t.highway_arrived;
  g.arrived_successes += t.highway_arrived && t.success;
  if (t.switch_step >= 0 && static_cast<size_t>(t.switch_step) < t.states.size()) {
    double ach = std::numeric_limits<double>::infinity();
    for (size_t k = t.switch_step; k < t.states.size(); ++k) ach = std::min(ach, l1(t.states[k]));
    achiever_closest_sum_[i] += ach;
    handover_sum_[i] += l1(t.states[t.switch_step]);
    handovers_[i]++;
  }
  if (t.placed) {
    placed_sum_[i] += std::abs(t.placed->x - goal.x) + std::abs(t.placed->y - goal.y);
    placements_[i]++;
  }
  if (t.success) {
    g.successes++;
    steps_sum_[i] += t.steps;
  }
  g.mean_steps = g.successes ? steps_sum_[i] / g.successes : 0;
  g.highway_arrivals = static_cast<double>(g.arrived) / g.trials;
  g.mean_closest = closest_sum_[i] / g.trials;
  g.mean_achiever_closest =
      handovers_[i] ? achiever_closest_sum_[i] / handovers_[i] : std::numeric_limits<double>::quiet_NaN();
  g.mean_handover = handovers_[i] ? handover_sum_[i] / handovers_[i] : std::numeric_limits<double>::quiet_NaN();
  g.mean_placed = placements_[i] ? placed_sum_[i] / placements_[i] : std::numeric_limits<double>::quiet_NaN();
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

// ", goal placed d from it" where the agent placed the goal (TrialRecord::placed), else nothing.
std::string placedText(double placed) {
  if (!std::isfinite(placed)) return "";
  char b[64];
  std::snprintf(b, sizeof b, ", goal placed %.2f from it", placed);
  return b;
}

// "highway arrived a/h (success after arrival s/a)", or "achiever only" without a highway.
std::string highwayText(int highway_trials, int arrived, int arrived_successes) {
  if (highway_trials == 0) return "achiever only";
  char b[96];
  std::snprintf(b, sizeof b, "highway arrived %d/%d (success after arrival %d/%d)", arrived, highway_trials,
                arrived_successes, arrived);
  return b;
}

// Sums over the rows.
struct Totals {
  int trials = 0, successes = 0, highway_trials = 0, arrived = 0, arrived_successes = 0;
  std::vector<int> within = std::vector<int>(EvalReport::radii().size(), 0);
  double achiever_closest = 0;  // mean of the rows' means that are defined
  double handover = 0;          // likewise
  int achiever_rows = 0;
  double placed = 0;            // mean of the rows' mean_placed that are defined
  int placed_rows = 0;
};
Totals totals(const std::vector<GoalResult>& goals) {
  Totals t;
  for (const GoalResult& g : goals) {
    t.trials += g.trials;
    t.successes += g.successes;
    t.highway_trials += g.highway_trials;
    t.arrived += g.arrived;
    t.arrived_successes += g.arrived_successes;
    for (size_t r = 0; r < t.within.size(); ++r) t.within[r] += g.within[r];
    if (std::isfinite(g.mean_achiever_closest)) {
      t.achiever_closest += g.mean_achiever_closest;
      t.handover += g.mean_handover;
      t.achiever_rows++;
    }
    if (std::isfinite(g.mean_placed)) {
      t.placed += g.mean_placed;
      t.placed_rows++;
    }
  }
  t.placed = t.placed_rows ? t.placed / t.placed_rows : std::nan("");
  t.achiever_closest = t.achiever_rows ? t.achiever_closest / t.achiever_rows : std::nan("");
  t.handover = t.achiever_rows ? t.handover / t.achiever_rows : std::nan("");
  return t;
}
}  // namespace

std::vector<double> EvalReport::withinShares() const {
  const Totals t = totals(goals_);
  std::vector<double> share;
  for (int w : t.within) share.push_back(t.trials ? static_cast<double>(w) / t.trials : 0.0);
  return share;
}

double EvalReport::highwayArrivalShare() const {
  const Totals t = totals(goals_);
  return t.highway_trials ? static_cast<double>(t.arrived) / t.highway_trials : std::nan("");
}

std::string EvalReport::goalLine(size_t i) const {
  const GoalResult& g = goals_.at(i);
  char line[240];
  std::snprintf(line, sizeof line,
                "  %-16s %d/%d  mean steps %6.1f  closest %6.2f  handed over at %6.2f  achiever closest %6.2f  ",
                g.name.c_str(), g.successes, g.trials, g.mean_steps, g.mean_closest, g.mean_handover,
                g.mean_achiever_closest);
  return line + highwayText(g.highway_trials, g.arrived, g.arrived_successes) + "  within " +
         withinText(g.within, g.trials) + placedText(g.mean_placed) + "\n";
}

std::string EvalReport::summaryLine() const {
  const Totals t = totals(goals_);
  char line[240];
  std::snprintf(line, sizeof line,
                "  success rate %.1f%% (%d/%d) from %s starts, mean closest approach %.2f, handed over at %.2f, "
                "achiever closest %.2f, ",
                100 * successRate(), t.successes, t.trials, starts_.c_str(), meanClosest(), t.handover,
                t.achiever_closest);
  return line + highwayText(t.highway_trials, t.arrived, t.arrived_successes) + ", within " +
         withinText(t.within, t.trials) + placedText(t.placed) + "\n";
}

std::string EvalReport::json() const {
  using Json = nlohmann::ordered_json;
  // JSON has no NaN: an undefined mean is null.
  auto number = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  const Totals t = totals(goals_);
  Json j;
  j["world"] = world_;
  j["starts"] = starts_;
  j["success_rate"] = successRate();
  j["mean_closest"] = meanClosest();
  j["achiever_closest"] = number(t.achiever_closest);
  j["handover"] = number(t.handover);
  j["placed"] = number(t.placed);
  j["radii"] = radii();
  j["within"] = withinShares();
  j["highway"] = {{"trials", t.highway_trials}, {"arrived", t.arrived}, {"successes_after_arrival", t.arrived_successes}};
  Json goals = Json::array();
  for (const GoalResult& g : goals_) {
    Json x;
    x["name"] = g.name;
    x["trials"] = g.trials;
    x["successes"] = g.successes;
    x["mean_steps"] = g.mean_steps;
    x["highway_trials"] = g.highway_trials;
    x["highway_arrivals"] = g.highway_arrivals;
    x["successes_after_arrival"] = g.arrived_successes;
    x["mean_closest"] = g.mean_closest;
    x["achiever_closest"] = number(g.mean_achiever_closest);
    x["handover"] = number(g.mean_handover);
    x["placed"] = number(g.mean_placed);
    x["within"] = g.within;
    goals.push_back(x);
  }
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

}  // namespace drs::core

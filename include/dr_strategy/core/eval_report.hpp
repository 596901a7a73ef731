#pragma once
// The evaluation report of a world's goal set: per-goal table, eval.json and the trajectories for
// map.png, from ground-truth trials. Torch-free and ROS-free, so that drs eval (in-process) and
// eval_goals (through the ROS action) build the same report.
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dr_strategy/core/types.hpp"

namespace drs::core {

/// Parses an evaluation's starts: "world" (0: the world's start) or "near:R" (R > 0 world units
/// from each goal, achiever only); returns R. Throws InvalidInput naming the text otherwise.
double parseStarts(const std::string& starts);
/// The text of parseStarts: "world" for 0, else "near:R".
std::string startsText(double near_radius);

/// One goal trial as the report sees it: ground truth and the strategy's hand-over.
struct TrialRecord {
  /// Ground truth at the start, then after every step (steps + 1 entries).
  std::vector<WorldState> states;
  /// Per entry of `states`: the phase that chose the step into it (the start: the first phase).
  std::vector<Phase> phases;
  int steps = 0;                 ///< steps taken
  bool success = false;          ///< the world's rule held at the last state (the trial stopped there)
  bool highway_arrived = false;  ///< the highway handed over by arriving at its landmark (not by its step limit)
  int switch_step = -1;          ///< step at which the achiever took over (0: achiever only; -1: never)
  /// Where the agent placed the goal, by the ground truth of the experience it matched the goal
  /// image to (agent.route.goal node | replay: the replay state nearest the image); none when
  /// the agent placed it otherwise or the truth is unknown.
  std::optional<Pose2> placed;
};

/// One goal's row of the report.
struct GoalResult {
  std::string name;
  Pose2 pose;                   ///< the goal's pose
  int trials = 0, successes = 0;
  double mean_steps = 0;        ///< mean steps of the successful trials
  double highway_arrivals = 0;  ///< fraction of trials whose highway phase arrived
  int highway_trials = 0;       ///< trials that began with the highway (switch_step != 0, or it arrived at once)
  int arrived = 0;              ///< trials whose highway arrived
  int arrived_successes = 0;    ///< successes among the arrived trials (the achiever after a good hand-over)
  double mean_closest = 0;      ///< closest L1 approach to the goal position, mean over trials
  /// Closest L1 approach from the achiever's hand-over on, mean over the trials that handed over
  /// (NaN if none did): the achiever's own result, apart from the highway's.
  double mean_achiever_closest = 0;
  /// L1 distance to the goal at the hand-over (the state the achiever started from), mean over
  /// the same trials (NaN if none): where the highway delivered the agent, by ground truth,
  /// whatever the agent believed about its arrival. Near starts: the start's distance.
  double mean_handover = 0;
  /// L1 distance from the goal to where the agent placed it (TrialRecord::placed), mean over the
  /// trials that placed it (NaN if none did): a goal image matched to another place shows here,
  /// where the arrival column would count it as arrived.
  double mean_placed = 0;
  /// Trials whose closest L1 approach came below each of EvalReport::radii(); a looser view
  /// beside the world's rule, never the success rate.
  std::vector<int> within;
};

/// The report of an evaluation: add every trial, then print, write eval.json and draw the map.
class EvalReport {
 public:
  /// A report for world `world` (named in eval.json) from `starts` ("world": the world's start;
  /// "near:R": R units from each goal, achiever only).
  explicit EvalReport(std::string world = "", std::string starts = "world");

  /// Radii (world units, L1 like the worlds' rule) of the `within` columns: 0.5 and 1.0.
  static const std::vector<double>& radii();

  /// Adds a trial of goal `name` at `goal`; a name other than the last row's starts a new row.
  void add(const std::string& name, const Pose2& goal, const TrialRecord& trial);

  /// The world's name.
  const std::string& world() const { return world_; }
  /// Where the trials started ("world" or "near:R").
  const std::string& starts() const { return starts_; }
  /// The per-goal rows, in the order added.
  const std::vector<GoalResult>& goals() const { return goals_; }
  /// Every trial added, in order.
  const std::vector<TrialRecord>& trials() const { return trials_; }
  /// Successes / trials over all goals, by the world's rule.
  double successRate() const;
  /// GoalResult::mean_closest averaged over goals.
  double meanClosest() const;
  /// Per radius of radii(): the share of all trials whose closest approach came below it.
  std::vector<double> withinShares() const;
  /// Trials whose highway arrived at the goal's landmark / trials that began with the highway
  /// (NaN if none did, as with near starts).
  double highwayArrivalShare() const;

  /// The printed line of row `i` (ends in a newline).
  std::string goalLine(size_t i) const;
  /// The printed summary line (ends in a newline).
  std::string summaryLine() const;
  /// eval.json: world, starts, success_rate, mean_closest, radii, within, highway (trials,
  /// arrived, successes after arrival), achiever_closest, handover, placed, goals.
  std::string json() const;
  /// Writes json() to `path` atomically.
  void writeJson(const std::string& path) const;
  /// Draws every trial onto `map` (a picture of the world): segments coloured by phase (blue
  /// highway, orange achiever, grey explorer), the end point green on success, red otherwise.
  /// `to_pixel` maps a world pose to the picture's (column, row).
  void drawTrajectories(Image& map, const std::function<std::pair<double, double>(const Pose2&)>& to_pixel) const;

 private:
  std::string world_, starts_;
  std::vector<GoalResult> goals_;
  std::vector<TrialRecord> trials_;
  std::vector<double> closest_sum_, steps_sum_;  // per row
  std::vector<double> achiever_closest_sum_;     // per row
  std::vector<double> handover_sum_;             // per row
  std::vector<int> handovers_;                   // per row
  std::vector<double> placed_sum_;               // per row
  std::vector<int> placements_;                  // per row
};

}  // namespace drs::core

#pragma once
// GoalServer: the dr_strategy node's serve rules over one agent and one env, ROS-free so that
// they are tested without a roscore (test/agent/test_goal_server.cpp). The node turns its service
// and action callbacks into serve() calls and its `checkpoint` topic into announce().
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>

#include "dr_strategy/agent/episode_runner.hpp"

namespace drs::agent {

/// Who asks for a goal: the rules differ for the service and the action.
enum class GoalCaller { Service, Action };

/// What serve() came to: refused (busy, preempted before it started) or the trial's trace.
struct ServeResult {
  bool accepted = false;
  std::string refusal;  ///< why not, when !accepted
  GoalTrace trace;      ///< when accepted
};

/// One goal at a time over `agent` and `env`. Contract:
/// - a service goal while any goal runs (or a checkpoint loads) is refused ("busy: ...");
/// - an action goal while a service goal runs is refused; while an action goal runs it preempts
///   it: the running goal stops before its next act (GoalEnd::Stopped) and the new one starts
///   once it has (a goal preempted while still waiting is refused);
/// - a checkpoint announced while a goal runs is loaded before the next goal; when idle, at once.
/// Thread-safe: serve() and announce() may be called from any threads.
class GoalServer {
 public:
  /// The start of every goal: the env's current observation (the node: RosEnv::observe()).
  using Observe = std::function<core::Observation()>;
  /// Loads a checkpoint into the agent; reports its own errors (keeps the old weights), never throws.
  using Loader = std::function<void(const std::string& path)>;

  /// Serves goals for `agent` on `env`; none of them is owned.
  GoalServer(core::Env& env, Agent& agent, Observe observe, Loader load);

  /// Runs `goal` under the rules. `stop` (a cancel, shutdown) is polled before every act;
  /// `observer` sees every step. What reachGoal throws (a refused action) is passed on, the
  /// server free again.
  ServeResult serve(GoalCaller caller, const GoalTarget& goal, const GoalLimits& limits,
                    const std::function<bool()>& stop = {}, const GoalObserver& observer = {});
  /// A new checkpoint at `path`: loads it now and returns true when idle, else keeps it for the
  /// next goal (the latest announcement wins) and returns false.
  bool announce(const std::string& path);
  /// True while a goal runs or a checkpoint loads.
  bool busy() const;

 private:
  void release();

  core::Env& env_;
  Agent& agent_;
  Observe observe_;
  Loader load_;
  enum class Busy { No, Service, Action, Loading };
  mutable std::mutex mutex_;  // guards busy_ and pending_
  std::condition_variable idle_;
  Busy busy_ = Busy::No;
  std::string pending_;
  std::atomic<std::uint64_t> action_generation_{0};  // bumped by every action goal: older ones stop
};

}  // namespace drs::agent

#include "dr_strategy/agent/goal_server.hpp"

namespace drs::agent {

namespace {
constexpr const char* kBusy = "busy: another goal is running (a second service goal is refused; the action preempts)";
}  // namespace

GoalServer::GoalServer(core::Env& env, Agent& agent, Observe observe, Loader load)
    : env_(env), agent_(agent), observe_(std::move(observe)), load_(std::move(load)) {}

ServeResult GoalServer::serve(GoalCaller caller, const GoalTarget& goal, const GoalLimits& limits,
                              const std::function<bool()>& stop, const GoalObserver& observer) {
  ServeResult res;
  std::string reload;
  std::uint64_t generation = 0;
  {
    std::unique_lock<std::mutex> l(mutex_);
    if (caller == GoalCaller::Service && busy_ != Busy::No) {
      res.refusal = kBusy;
      return res;
    }
    if (caller == GoalCaller::Action) {
      if (busy_ == Busy::Service) {
        res.refusal = "busy: a service goal is running";
        return res;
      }
      generation = ++action_generation_;
      idle_.wait(l, [&] { return busy_ == Busy::No || generation != action_generation_; });
      if (generation != action_generation_) {
        res.refusal = "preempted by a newer goal before it started";
        return res;
      }
    }
    busy_ = caller == GoalCaller::Service ? Busy::Service : Busy::Action;
    std::swap(reload, pending_);
  }
  try {
    if (!reload.empty()) load_(reload);
    auto watch = [&](const GoalStep& s) {
      if (stop && stop()) return false;
      if (caller == GoalCaller::Action && generation != action_generation_) return false;
      return !observer || observer(s);
    };
    res.trace = reachGoal(env_, agent_, goal, observe_(), limits, watch);
    res.accepted = true;
  } catch (...) {
    release();
    throw;
  }
  release();
  return res;
}

bool GoalServer::announce(const std::string& path) {
  {
    std::lock_guard<std::mutex> l(mutex_);
    if (busy_ != Busy::No) {
      pending_ = path;
      return false;
    }
    busy_ = Busy::Loading;  // a service goal arriving now is refused, an action goal waits
  }
  load_(path);
  release();
  return true;
}

bool GoalServer::busy() const {
  std::lock_guard<std::mutex> l(mutex_);
  return busy_ != Busy::No;
}

void GoalServer::release() {
  {
    std::lock_guard<std::mutex> l(mutex_);
    busy_ = Busy::No;
  }
  idle_.notify_all();
}

}  // namespace drs::agent

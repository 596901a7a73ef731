// The strategy's state machine (src/agent/strategy.cpp) on scripted inputs: no model needed.
#include <gtest/gtest.h>

#include "dr_strategy/agent/strategy.hpp"

using namespace drs;
using namespace drs::agent;

namespace {

AgentConfig config() {
  AgentConfig c;
  c.strategy.curious_every = 10;
  c.strategy.highway_steps_train = 4;
  c.strategy.highway_steps_eval = 6;
  c.strategy.arrive_mse = 0.07;
  return c;
}

// Inputs whose landmark MSE follows `mse` (one value per call, the last repeated).
struct Script {
  std::vector<double> mse;
  size_t calls = 0;
  int curiosity_calls = 0;
  StrategyInputs inputs() {
    StrategyInputs in;
    in.landmark_mse = [this](int) { return mse[std::min(calls++, mse.size() - 1)]; };
    in.curiosity = [this] {
      ++curiosity_calls;
      return std::vector<double>{0, 0, 1, 0};  // always landmark 2
    };
    in.lexa_goals = [] { return std::int64_t{5}; };
    return in;
  }
};

}  // namespace

TEST(Strategy, GoalModeHandsOverAtArrivalOrAtTheEvalLimit) {
  std::mt19937_64 rng(0);
  std::int64_t lexa = 0;
  {
    Strategy s(config());
    Script sc{{1.0, 1.0, 0.01}};
    s.beginGoal(3);
    auto in = sc.inputs();
    std::vector<core::Phase> phases;
    for (int k = 0; k < 5; ++k) {
      phases.push_back(s.next(in, rng, lexa));
      s.acted();
    }
    EXPECT_EQ(phases, (std::vector<core::Phase>{core::Phase::Highway, core::Phase::Highway, core::Phase::Achiever, core::Phase::Achiever,
                                          core::Phase::Achiever}));
    EXPECT_EQ(s.info().switch_step, 2);
    EXPECT_TRUE(s.info().highway_arrived);
    EXPECT_EQ(s.info().landmark, 3);
    EXPECT_EQ(sc.calls, 3u);  // the MSE is asked only while the highway drives
  }
  {
    Strategy s(config());
    Script sc{{1.0}};
    s.beginGoal(1);
    auto in = sc.inputs();
    for (int k = 0; k < 6; ++k) {
      EXPECT_EQ(s.next(in, rng, lexa), core::Phase::Highway) << k;
      s.acted();
    }
    EXPECT_EQ(s.next(in, rng, lexa), core::Phase::Achiever);
    EXPECT_EQ(s.info().switch_step, 6);
    EXPECT_FALSE(s.info().highway_arrived);
  }
}

TEST(Strategy, OverARouteGraphArrivalIsTheGoalsNodeNotTheLandmarkTest) {
  std::mt19937_64 rng(0);
  std::int64_t lexa = 0;
  Strategy s(config());
  Script sc{{0.01}};  // the landmark test would hand over at once
  s.beginGoal(3);
  auto in = sc.inputs();
  int step = 0;
  in.arrived = [&](int l) { return l == 3 && step >= 4; };  // in the goal's node from step 4
  std::vector<core::Phase> phases;
  for (; step < 6; ++step) {
    phases.push_back(s.next(in, rng, lexa));
    s.acted();
  }
  EXPECT_EQ(phases, (std::vector<core::Phase>{core::Phase::Highway, core::Phase::Highway, core::Phase::Highway, core::Phase::Highway,
                                        core::Phase::Achiever, core::Phase::Achiever}));
  EXPECT_EQ(s.info().switch_step, 4);
  EXPECT_TRUE(s.info().highway_arrived);
  // Exploring over the graph: the picked landmark's node decides, not the landmark test.
  s.beginExplore();
  Script ex{{0.01}};
  auto in2 = ex.inputs();
  bool there = false;
  in2.arrived = [&](int l) { return l == 2 && there; };
  EXPECT_EQ(s.next(in2, rng, lexa), core::Phase::Highway);  // picked landmark 2, not there yet
  s.acted();
  there = true;
  EXPECT_EQ(s.next(in2, rng, lexa), core::Phase::Explorer);
}

TEST(Strategy, WithoutStrategicAchievementTheAchieverDrivesFromTheStart) {
  AgentConfig c = config();
  c.strategy.strategic_achieve = false;
  Strategy s(c);
  std::mt19937_64 rng(0);
  std::int64_t lexa = 0;
  Script sc{{1.0}};
  s.beginGoal(0);
  auto in = sc.inputs();
  EXPECT_EQ(s.next(in, rng, lexa), core::Phase::Achiever);
  EXPECT_EQ(s.info().switch_step, 0);
  EXPECT_EQ(sc.calls, 0u);
}

TEST(Strategy, ExplorationPicksACuriousLandmarkEveryTFSteps) {
  Strategy s(config());
  std::mt19937_64 rng(0);
  std::int64_t lexa = 0;
  Script sc{{1.0}};  // never arrives: T_L (4 steps) ends the highway
  s.beginExplore();
  auto in = sc.inputs();
  std::vector<core::Phase> phases;
  for (int k = 0; k < 12; ++k) {
    phases.push_back(s.next(in, rng, lexa));
    s.acted();
  }
  EXPECT_EQ(sc.curiosity_calls, 2);  // at steps 0 and 10
  EXPECT_EQ(s.info().landmark, 2);
  EXPECT_EQ(s.curiosity(), (std::vector<double>{0, 0, 1, 0}));
  for (int k = 0; k < 12; ++k) {
    const bool highway = k < 4 || k >= 10;
    EXPECT_EQ(phases[k], highway ? core::Phase::Highway : core::Phase::Explorer) << k;
  }
  EXPECT_EQ(lexa, -1);
}

TEST(Strategy, LexaExploreDrivesTheAchieverToADrawnReplayGoal) {
  AgentConfig c = config();
  c.kind = "lexa_explore";
  c.strategy.strategic_explore = false;
  Strategy s(c);
  std::mt19937_64 rng(0);
  std::int64_t lexa = -1;
  Script sc{{1.0}};
  s.beginExplore();
  auto in = sc.inputs();
  EXPECT_EQ(s.next(in, rng, lexa), core::Phase::Achiever);
  EXPECT_GE(lexa, 0);
  EXPECT_LT(lexa, 5);
  s.acted();
  for (int k = 1; k < 4; ++k) {
    EXPECT_EQ(s.next(in, rng, lexa), core::Phase::Achiever);
    EXPECT_EQ(lexa, -1);
    s.acted();
  }
  EXPECT_EQ(s.next(in, rng, lexa), core::Phase::Explorer);
  EXPECT_EQ(sc.curiosity_calls, 0);
}

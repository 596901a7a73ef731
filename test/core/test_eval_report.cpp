// EvalReport: the per-goal rows, the looser radii beside the world's rule, eval.json and the map.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "dr_strategy/core/eval_report.hpp"

using namespace drs;

namespace {

// A straight trial from (0, 0) towards +x, `steps` steps of `dx`.
TrialRecord line(int steps, double dx, bool success, bool arrived = false) {
  TrialRecord t;
  for (int k = 0; k <= steps; ++k) {
    t.states.push_back(WorldState{Pose2{k * dx, 0, 0}, {}});
    t.phases.push_back(k <= 1 ? Phase::Highway : Phase::Achiever);
  }
  t.steps = steps;
  t.success = success;
  t.highway_arrived = arrived;
  t.switch_step = 1;
  return t;
}

}  // namespace

TEST(EvalReport, RowsCountTrialsSuccessesClosestApproachAndRadii) {
  EvalReport r("w");
  const Pose2 a{3, 0, 0}, b{0, 4, 0};
  r.add("a", a, line(3, 1.0, true, true));   // reaches x = 3: closest 0
  r.add("a", a, line(2, 1.1, false));        // ends at 2.2: closest 0.8
  r.add("b", b, line(2, 1.0, false, true));  // closest |dx| + |dy| from (0, 0) = 4
  ASSERT_EQ(r.goals().size(), 2u);
  const GoalResult& g = r.goals()[0];
  EXPECT_EQ(g.trials, 2);
  EXPECT_EQ(g.successes, 1);
  EXPECT_DOUBLE_EQ(g.mean_steps, 3);
  EXPECT_DOUBLE_EQ(g.highway_arrivals, 0.5);
  EXPECT_NEAR(g.mean_closest, 0.4, 1e-12);
  EXPECT_EQ(g.within, (std::vector<int>{1, 2}));  // below 0.5: one trial; below 1.0: both
  EXPECT_DOUBLE_EQ(r.goals()[1].mean_closest, 4);
  EXPECT_EQ(r.goals()[1].within, (std::vector<int>{0, 0}));
  EXPECT_NEAR(r.successRate(), 1.0 / 3, 1e-12);
  EXPECT_NEAR(r.meanClosest(), (0.4 + 4) / 2, 1e-12);
  EXPECT_EQ(r.trials().size(), 3u);
  EXPECT_NE(r.goalLine(0).find("1/2"), std::string::npos) << r.goalLine(0);
  EXPECT_NE(r.summaryLine().find("success rate 33.3% (1/3)"), std::string::npos) << r.summaryLine();
  EXPECT_NE(r.summaryLine().find("0.5: 1/3, 1: 2/3"), std::string::npos) << r.summaryLine();
}

TEST(EvalReport, JsonHasTheWorldTheRatesAndEveryGoal) {
  EvalReport r("four_rooms");
  r.add("a", Pose2{3, 0, 0}, line(3, 1.0, true));
  r.add("b", Pose2{0, 4, 0}, line(1, 1.0, false));
  auto j = nlohmann::json::parse(r.json());
  EXPECT_EQ(j["world"], "four_rooms");
  EXPECT_DOUBLE_EQ(j["success_rate"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j["mean_closest"].get<double>(), (0 + 4) / 2.0);
  EXPECT_EQ(j["radii"], (std::vector<double>{0.5, 1.0}));
  EXPECT_EQ(j["within"], (std::vector<double>{0.5, 0.5}));
  ASSERT_EQ(j["goals"].size(), 2u);
  EXPECT_EQ(j["goals"][1]["name"], "b");
  EXPECT_EQ(j["goals"][0]["successes"], 1);
  EXPECT_EQ(j["goals"][0]["within"], (std::vector<int>{1, 1}));
}

TEST(EvalReport, TrajectoriesAreDrawnByPhaseWithTheEndBySuccess) {
  EvalReport r("w");
  r.add("a", Pose2{3, 0, 0}, line(3, 1.0, true));
  Image map(40, 10);
  r.drawTrajectories(map, [](const Pose2& p) { return std::make_pair(5 + 10 * p.x, 5.0); });
  auto px = [&](int x) { return std::vector<int>{map.at(x, 5)[0], map.at(x, 5)[1], map.at(x, 5)[2]}; };
  EXPECT_EQ(px(10), (std::vector<int>{40, 120, 255}));  // the highway's step (0 -> 1)
  EXPECT_EQ(px(22), (std::vector<int>{255, 150, 0}));   // the achiever's (1 -> 3)
  EXPECT_EQ(px(35), (std::vector<int>{0, 230, 0}));     // the end point: success
}

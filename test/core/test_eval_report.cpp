// EvalReport: the per-goal rows, the looser radii beside the world's rule, eval.json and the map.
#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "dr_strategy/core/error.hpp"
#include "dr_strategy/core/eval_report.hpp"
#include "trials.hpp"

using namespace drs;

TEST(EvalReport, RowsCountTrialsSuccessesClosestApproachAndRadii) {
  core::EvalReport r("w");
  const core::Pose2 a{3, 0, 0}, b{0, 4, 0};
  r.add("a", a, test::straightTrial(3, 1.0, true, true));   // reaches x = 3: closest 0
  r.add("a", a, test::straightTrial(2, 1.1, false));        // ends at 2.2: closest 0.8
  r.add("b", b, test::straightTrial(2, 1.0, false, true));  // closest |dx| + |dy| from (0, 0) = 4
  ASSERT_EQ(r.goals().size(), 2u);
  const core::GoalResult& g = r.goals()[0];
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
  core::EvalReport r("four_rooms");
  r.add("a", core::Pose2{3, 0, 0}, test::straightTrial(3, 1.0, true));
  r.add("b", core::Pose2{0, 4, 0}, test::straightTrial(1, 1.0, false));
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
  core::EvalReport r("w");
  r.add("a", core::Pose2{3, 0, 0}, test::straightTrial(3, 1.0, true));
  core::Image map(40, 10);
  r.drawTrajectories(map, [](const core::Pose2& p) { return std::make_pair(5 + 10 * p.x, 5.0); });
  auto px = [&](int x) { return std::vector<int>{map.at(x, 5)[0], map.at(x, 5)[1], map.at(x, 5)[2]}; };
  EXPECT_EQ(px(10), (std::vector<int>{40, 120, 255}));  // the highway's step (0 -> 1)
  EXPECT_EQ(px(22), (std::vector<int>{255, 150, 0}));   // the achiever's (1 -> 3)
  EXPECT_EQ(px(35), (std::vector<int>{0, 230, 0}));     // the end point: success
}

TEST(EvalReport, TheHighwaysArrivalIsSplitFromTheAchieversResultAfterTheHandOver) {
  core::EvalReport r("w");
  const core::Pose2 a{3, 0, 0};
  // Arrived and succeeded; arrived and failed, ending at 2.2 (achiever closest 0.8); never handed over.
  r.add("a", a, test::straightTrial(3, 1.0, true, true));
  r.add("a", a, test::straightTrial(2, 1.1, false, true));
  core::TrialRecord never = test::straightTrial(2, 0.5, false);
  never.switch_step = -1;
  r.add("a", a, never);
  const core::GoalResult& g = r.goals()[0];
  EXPECT_EQ(g.highway_trials, 3);
  EXPECT_EQ(g.arrived, 2);
  EXPECT_EQ(g.arrived_successes, 1);
  EXPECT_NEAR(g.mean_achiever_closest, (0 + 0.8) / 2, 1e-12);  // only the trials that handed over
  EXPECT_NEAR(g.mean_handover, (2.0 + 1.9) / 2, 1e-12);         // the states at the hand-overs (x 1.0, 1.1)
  EXPECT_NE(r.goalLine(0).find("handed over at   1.95"), std::string::npos) << r.goalLine(0);
  EXPECT_NE(r.goalLine(0).find("highway arrived 2/3 (success after arrival 1/2)"), std::string::npos)
      << r.goalLine(0);
  auto j = nlohmann::json::parse(r.json());
  EXPECT_EQ(j["starts"], "world");
  EXPECT_EQ(j["highway"]["trials"], 3);
  EXPECT_EQ(j["highway"]["arrived"], 2);
  EXPECT_EQ(j["highway"]["successes_after_arrival"], 1);
  EXPECT_NEAR(j["achiever_closest"].get<double>(), 0.4, 1e-12);
  EXPECT_NEAR(j["handover"].get<double>(), 1.95, 1e-12);
  EXPECT_NEAR(j["goals"][0]["handover"].get<double>(), 1.95, 1e-12);
}

TEST(EvalReport, AchieverOnlyTrialsFromNearStartsHaveNoHighwayColumn) {
  core::EvalReport r("w", "near:3");
  core::TrialRecord t = test::straightTrial(3, 0.5, false);  // ends at x = 1.5
  t.switch_step = 0;
  r.add("a", core::Pose2{3, 0, 0}, t);
  EXPECT_EQ(r.goals()[0].highway_trials, 0);
  EXPECT_NEAR(r.goals()[0].mean_achiever_closest, 1.5, 1e-12);  // every state from step 0 on
  EXPECT_NEAR(r.goals()[0].mean_handover, 3.0, 1e-12);          // the start
  EXPECT_NE(r.goalLine(0).find("achiever only"), std::string::npos) << r.goalLine(0);
  EXPECT_NE(r.summaryLine().find("from near:3 starts"), std::string::npos) << r.summaryLine();
  auto j = nlohmann::json::parse(r.json());
  EXPECT_EQ(j["starts"], "near:3");
  // A row without hand-overs has no achiever result: null in JSON, not NaN.
  core::EvalReport none("w");
  core::TrialRecord n = test::straightTrial(1, 1.0, false);
  n.switch_step = -1;
  none.add("a", core::Pose2{3, 0, 0}, n);
  EXPECT_TRUE(std::isnan(none.goals()[0].mean_achiever_closest));
  EXPECT_TRUE(nlohmann::json::parse(none.json())["goals"][0]["achiever_closest"].is_null());
  EXPECT_TRUE(nlohmann::json::parse(none.json())["goals"][0]["handover"].is_null());
}

TEST(EvalReport, StartsParseWorldAndNearRadiiAndRefuseTheRest) {
  EXPECT_EQ(core::parseStarts("world"), 0);
  EXPECT_DOUBLE_EQ(core::parseStarts("near:3"), 3);
  EXPECT_DOUBLE_EQ(core::parseStarts("near:0.5"), 0.5);
  EXPECT_EQ(core::startsText(0), "world");
  EXPECT_EQ(core::startsText(3), "near:3");
  for (const char* bad : {"near:", "near:0", "near:-1", "near:3x", "near:nan", "far:3", "", "3"})
    EXPECT_THROW(core::parseStarts(bad), core::InvalidInput) << bad;
}

TEST(EvalReport, AHighwayThatArrivesAtOnceCountsAsAnArrivedHighwayTrial) {
  core::EvalReport r("w");
  core::TrialRecord at_once = test::straightTrial(2, 1.0, false, true);
  at_once.switch_step = 0;  // already at the goal's landmark when the goal came
  core::TrialRecord achiever_only = test::straightTrial(2, 1.0, false, false);
  achiever_only.switch_step = 0;
  r.add("a", core::Pose2{3, 0, 0}, at_once);
  r.add("a", core::Pose2{3, 0, 0}, achiever_only);
  EXPECT_EQ(r.goals()[0].highway_trials, 1);
  EXPECT_EQ(r.goals()[0].arrived, 1);
  EXPECT_DOUBLE_EQ(r.highwayArrivalShare(), 1.0);
  core::EvalReport near("w", "near:3");
  near.add("a", core::Pose2{3, 0, 0}, achiever_only);
  EXPECT_TRUE(std::isnan(near.highwayArrivalShare()));
}

TEST(EvalReport, WhereTheAgentPlacedAGoalIsItsDistanceFromTheGoalAndAbsentWhenUnknown) {
  core::EvalReport r("w");
  const core::Pose2 goal{3, 0, 0};
  core::TrialRecord near = test::straightTrial(3, 1.0, true, true);
  near.placed = core::Pose2{3.5, -0.5, 0};  // L1 1.0 from the goal
  core::TrialRecord far = test::straightTrial(3, 1.0, false, true);
  far.placed = core::Pose2{-20, 4, 1};  // another room: L1 27, though its highway "arrived"
  core::TrialRecord unknown = test::straightTrial(3, 1.0, false, true);
  r.add("a", goal, near);
  r.add("a", goal, far);
  r.add("a", goal, unknown);  // placed otherwise: not in the mean
  r.add("b", goal, unknown);
  EXPECT_NEAR(r.goals()[0].mean_placed, (1.0 + 27.0) / 2, 1e-12);
  EXPECT_TRUE(std::isnan(r.goals()[1].mean_placed));
  EXPECT_NE(r.goalLine(0).find("goal placed 14.00 from it"), std::string::npos) << r.goalLine(0);
  EXPECT_EQ(r.goalLine(1).find("placed"), std::string::npos) << r.goalLine(1);
  EXPECT_NE(r.summaryLine().find("goal placed 14.00 from it"), std::string::npos) << r.summaryLine();
  auto j = nlohmann::json::parse(r.json());
  EXPECT_NEAR(j["placed"].get<double>(), 14.0, 1e-12);
  EXPECT_NEAR(j["goals"][0]["placed"].get<double>(), 14.0, 1e-12);
  EXPECT_TRUE(j["goals"][1]["placed"].is_null());
}

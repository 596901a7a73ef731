// curves: the evaluation log of a run, the fidelity lines of its metrics, and curves.png.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "dr_strategy/core/curves.hpp"
#include "dr_strategy/core/error.hpp"
#include "dr_strategy/core/plot.hpp"
#include "trials.hpp"

using namespace drs;
namespace fs = std::filesystem;

namespace {

std::string tempRun(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("drs_curves_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

bool hasColour(const core::Image& im, int k) {
  std::uint8_t c[3];
  core::paletteColour(k, c);
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x)
      if (im.at(x, y)[0] == c[0] && im.at(x, y)[1] == c[1] && im.at(x, y)[2] == c[2]) return true;
  return false;
}

}  // namespace

TEST(Curves, EvaluationsAndFidelityPointsComeBackFromTheRunsLogs) {
  const std::string run = tempRun("a");
  core::EvalReport early("w"), late("w"), near("w", "near:3");
  early.add("g", core::Pose2{3, 0, 0}, test::straightTrial(2, 1.1, false, false));  // closest 0.8: within 1.0 only
  early.add("g", core::Pose2{3, 0, 0}, test::straightTrial(1, 1.0, false, true));   // closest 2
  late.add("g", core::Pose2{3, 0, 0}, test::straightTrial(3, 1.0, true, true));     // reaches it
  near.add("g", core::Pose2{3, 0, 0}, test::straightTrial(3, 1.0, true, false));
  core::appendEvalPoint(run, 10000, 600, early);
  core::appendEvalPoint(run, 20000, 1500, near);  // another rung: not on the run's curves
  core::appendEvalPoint(run, 20000, 1200, late);
  {
    std::ofstream m(run + "/metrics.jsonl");
    m << "{\"frames\": 5000, \"updates\": 40, \"wall_s\": 300, \"wm/loss\": 3.5}\n";
    m << "{\"frames\": 5000, \"updates\": 40, \"wall_s\": 310, \"fidelity/floor\": 1.5, \"fidelity/pos_k5\": 2.5, "
         "\"fidelity/pos_k15\": -1e+30}\n";
    m << "{\"frames\": 10000, \"updates\": 90, \"wall_s\": 620, \"fidelity/floor\": 1.2, \"fidelity/pos_k5\": 2.0, "
         "\"fidelity/pos_k15\": 3.0}\n";
    m << "{\"frames\": 10050, \"upd";  // killed while writing
  }
  const core::RunCurves c = core::loadCurves(run);
  EXPECT_EQ(c.label, "a");
  ASSERT_EQ(c.evals.size(), 2u);
  EXPECT_DOUBLE_EQ(c.evals[0].frames, 10000);
  EXPECT_DOUBLE_EQ(c.evals[0].wall_s, 600);
  EXPECT_DOUBLE_EQ(c.evals[0].success, 0);
  EXPECT_EQ(c.evals[0].within, (std::vector<double>{0.0, 0.5}));
  EXPECT_NEAR(c.evals[0].closest, 1.4, 1e-9);
  EXPECT_DOUBLE_EQ(c.evals[0].highway_arrival, 0.5);
  EXPECT_DOUBLE_EQ(c.evals[1].success, 1);
  EXPECT_DOUBLE_EQ(c.evals[1].highway_arrival, 1);
  ASSERT_EQ(c.fidelity.size(), 2u);
  EXPECT_TRUE(std::isnan(c.fidelity[0].pos_k15));  // written as -1e30: it was not finite
  EXPECT_DOUBLE_EQ(c.fidelity[0].pos_k5, 2.5);
  EXPECT_DOUBLE_EQ(c.fidelity[1].floor, 1.2);
  EXPECT_DOUBLE_EQ(c.fidelity[1].pos_k15, 3.0);
  EXPECT_DOUBLE_EQ(c.fidelity[1].wall_s, 620);
  fs::remove_all(fs::path(run).parent_path());
}

TEST(Curves, APictureHoldsEachRunInItsColourAndARunWithoutLogsIsEmpty) {
  const std::string a = tempRun("a"), b = tempRun("b");
  core::EvalReport r("w");
  r.add("g", core::Pose2{3, 0, 0}, test::straightTrial(2, 1.1, false, true));
  core::appendEvalPoint(a, 1000, 60, r);
  core::appendEvalPoint(a, 2000, 120, r);
  const core::RunCurves empty = core::loadCurves(b);
  EXPECT_TRUE(empty.evals.empty());
  EXPECT_TRUE(empty.fidelity.empty());
  const core::Image one = core::drawCurves({core::loadCurves(a)});
  for (int measure : {0, 1, 2}) EXPECT_TRUE(hasColour(one, measure)) << measure;  // rule, 0.5, 1.0
  EXPECT_GT(one.width, 4 * 400);   // four charts in a row
  EXPECT_GT(one.height, 2 * 300);  // against frames, then against minutes
  core::RunCurves second = core::loadCurves(a);
  second.label = "b";
  for (auto& p : second.evals) p.closest += 1;
  const core::Image two = core::drawCurves({core::loadCurves(a), second});
  ASSERT_EQ(two.width, one.width);
  EXPECT_NE(two.data, one.data);  // the second run's lines
  core::writeCurves({core::loadCurves(a)}, a + "/curves.png");
  EXPECT_TRUE(fs::exists(a + "/curves.png"));
  EXPECT_THROW(core::loadCurves(a + "/missing"), core::InvalidInput);
  fs::remove_all(fs::path(a).parent_path());
}

// Progress lines: the rate is the recent one, not the average since the start.
#include <gtest/gtest.h>

#include <chrono>
#include <sstream>
#include <thread>

#include "dr_strategy/core/progress.hpp"

using namespace drs;

namespace {
double lastRate(const std::string& text) {
  auto end = text.rfind("/s ETA");
  auto begin = text.rfind(' ', end - 1);
  return std::stod(text.substr(begin + 1, end - begin - 1));
}
}  // namespace

TEST(Progress, RateFollowsRecentWorkAfterAFastStart) {
  std::ostringstream out;
  core::Progress p("train", 1000000, out, 0.0);
  p.update(100000);  // a burst (seed frames) at once: the first line shows the overall rate
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  p.update(100010);  // then 10 units in 0.2 s: about 50/s, far below the burst's
  double rate = lastRate(out.str());
  EXPECT_GT(rate, 5.0);
  EXPECT_LT(rate, 100.0) << out.str();
  EXPECT_NE(out.str().find("train 100010/1000000 (10%)"), std::string::npos) << out.str();
}

TEST(Progress, AResumedCountShowsButDoesNotCountInTheRate) {
  std::ostringstream out;
  core::Progress p("train", 100000, out, 0.0, /*start=*/50000);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  p.update(50010);  // 10 units in 0.2 s, not 50,010
  EXPECT_NE(out.str().find("train 50010/100000 (50%)"), std::string::npos) << out.str();
  EXPECT_LT(lastRate(out.str()), 100.0) << out.str();
}

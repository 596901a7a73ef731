// rostest: the dr_strategy node's reach_goal_image service and action as a client sees them
// (tiny preset, four_rooms at 16x16, an untrained or briefly trained agent: wiring, not skill).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>

#include <actionlib/client/simple_action_client.h>
#include <ros/ros.h>
#include <std_msgs/String.h>

#include "dr_strategy/EvalGoals.h"
#include "dr_strategy/ReachGoalImage.h"
#include "dr_strategy/ReachGoalImageAction.h"

namespace {

using Client = actionlib::SimpleActionClient<dr_strategy::ReachGoalImageAction>;

sensor_msgs::Image goalImage(int i = 0) {
  dr_strategy::EvalGoals eg;
  EXPECT_TRUE(ros::service::waitForService("/simulator/eval_goals", ros::Duration(30)));
  EXPECT_TRUE(ros::service::call("/simulator/eval_goals", eg));
  EXPECT_GT(eg.response.goals.size(), static_cast<size_t>(i));
  return eg.response.goals.at(i).image;
}

dr_strategy::ReachGoalImage reach(const sensor_msgs::Image& img, int max_steps, float reach_distance = 0) {
  dr_strategy::ReachGoalImage s;
  s.request.goal = img;
  s.request.max_steps = max_steps;
  s.request.reach_distance = reach_distance;
  EXPECT_TRUE(ros::service::waitForService("/reach_goal_image", ros::Duration(60)));
  EXPECT_TRUE(ros::service::call("/reach_goal_image", s));
  return s;
}

// The same picture in another encoding and size.
sensor_msgs::Image convert(const sensor_msgs::Image& rgb, const std::string& enc, int scale) {
  sensor_msgs::Image m;
  m.width = rgb.width * scale;
  m.height = rgb.height * scale;
  m.encoding = enc;
  const int ch = enc == "mono8" ? 1 : enc == "rgba8" || enc == "bgra8" ? 4 : 3;
  m.step = m.width * ch;
  m.data.resize(static_cast<size_t>(m.step) * m.height);
  for (unsigned y = 0; y < m.height; ++y)
    for (unsigned x = 0; x < m.width; ++x) {
      const std::uint8_t* s = &rgb.data[(y / scale) * rgb.step + (x / scale) * 3];
      std::uint8_t* d = &m.data[y * m.step + x * ch];
      if (ch == 1) d[0] = static_cast<std::uint8_t>((s[0] + s[1] + s[2]) / 3);
      else if (enc[0] == 'b') d[0] = s[2], d[1] = s[1], d[2] = s[0];
      else d[0] = s[0], d[1] = s[1], d[2] = s[2];
      if (ch == 4) d[3] = 255;
    }
  return m;
}

void expectWellFormed(const dr_strategy::ReachGoalImage::Response& r, int max_steps) {
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_FALSE(r.message.empty());
  EXPECT_GE(r.steps, 0);
  EXPECT_LE(r.steps, max_steps);
  EXPECT_TRUE(std::isfinite(r.distance));
  EXPECT_GE(r.landmark, -1);
  EXPECT_GE(r.switch_step, -1);
  EXPECT_LE(r.switch_step, r.steps);
  if (!r.reached) EXPECT_EQ(r.steps, max_steps) << r.message;
}

}  // namespace

TEST(AgentNode, ServiceReachesOrFailsWithAReason) {
  const auto img = goalImage(0);
  auto s = reach(img, 40);
  expectWellFormed(s.response, 40);
  // Never stop early: runs to the limit and says so.
  auto t = reach(img, 25, -1.0f);
  expectWellFormed(t.response, 25);
  EXPECT_FALSE(t.response.reached);
  EXPECT_EQ(t.response.steps, 25);
  EXPECT_NE(t.response.message.find("step limit"), std::string::npos) << t.response.message;
}

TEST(AgentNode, GoalImagesInOtherEncodingsAndSizesAreAccepted) {
  const auto img = goalImage(1);
  for (const char* enc : {"bgr8", "rgba8", "bgra8", "mono8"}) {
    auto s = reach(convert(img, enc, 3), 5, -1.0f);
    expectWellFormed(s.response, 5);
  }
}

TEST(AgentNode, BadGoalImagesAreRefusedAndTheNodeKeepsServing) {
  sensor_msgs::Image empty;
  auto a = reach(empty, 5);
  EXPECT_FALSE(a.response.success);
  EXPECT_NE(a.response.message.find("empty"), std::string::npos) << a.response.message;
  auto bad = goalImage(0);
  bad.encoding = "16UC1";
  auto b = reach(bad, 5);
  EXPECT_FALSE(b.response.success);
  EXPECT_NE(b.response.message.find("encoding"), std::string::npos) << b.response.message;
  auto shortdata = goalImage(0);
  shortdata.data.resize(shortdata.data.size() / 2);
  auto c = reach(shortdata, 5);
  EXPECT_FALSE(c.response.success);
  EXPECT_FALSE(c.response.message.empty());
  // A width whose row size wraps round in 32 bits (rgba8, 2^30 + 1 wide, step 4, 4 bytes).
  sensor_msgs::Image wrap;
  wrap.width = (1u << 30) + 1;
  wrap.height = 1;
  wrap.step = 4;
  wrap.encoding = "rgba8";
  wrap.data.assign(4, 0);
  auto d = reach(wrap, 5);
  EXPECT_FALSE(d.response.success);
  EXPECT_NE(d.response.message.find("limit"), std::string::npos) << d.response.message;
  auto padded_long = goalImage(0);
  padded_long.data.resize(padded_long.data.size() + 928);
  auto e = reach(padded_long, 5);
  EXPECT_FALSE(e.response.success);
  EXPECT_NE(e.response.message.find("does not match"), std::string::npos) << e.response.message;
  auto ok = reach(goalImage(0), 5, -1.0f);
  expectWellFormed(ok.response, 5);
}

TEST(AgentNode, ActionGivesFeedbackAndCanBePreempted) {
  ros::NodeHandle nh;
  // Declared before the client, so that they outlive it: feedback may still arrive until it is gone.
  std::atomic<int> feedback{0}, last_step{0};
  std::atomic<bool> phase_ok{true};
  Client ac(nh, "reach_goal_image", true);
  ASSERT_TRUE(ac.waitForServer(ros::Duration(30)));
  dr_strategy::ReachGoalImageGoal g;
  g.goal = goalImage(2);
  g.max_steps = 100000;
  g.reach_distance = -1;
  ac.sendGoal(g, {}, {}, [&](const dr_strategy::ReachGoalImageFeedbackConstPtr& fb) {
    ++feedback;
    last_step = fb->step;
    if (fb->phase != "highway" && fb->phase != "achiever") phase_ok = false;
  });
  for (int i = 0; i < 300 && feedback < 20; ++i) ros::Duration(0.05).sleep();
  EXPECT_GE(feedback, 20);
  EXPECT_TRUE(phase_ok);
  // A service goal while the action runs is refused.
  auto busy = reach(goalImage(0), 5);
  EXPECT_FALSE(busy.response.success);
  EXPECT_NE(busy.response.message.find("busy"), std::string::npos) << busy.response.message;
  ac.cancelGoal();
  ASSERT_TRUE(ac.waitForResult(ros::Duration(30)));
  EXPECT_EQ(ac.getState(), actionlib::SimpleClientGoalState::PREEMPTED);
  ASSERT_TRUE(ac.getResult());
  EXPECT_GT(ac.getResult()->steps, 0);
  EXPECT_LT(ac.getResult()->steps, 100000);
}

TEST(AgentNode, ANewActionGoalPreemptsTheRunningOne) {
  ros::NodeHandle nh;
  Client first(nh, "reach_goal_image", true), second(nh, "reach_goal_image", true);
  ASSERT_TRUE(first.waitForServer(ros::Duration(30)));
  ASSERT_TRUE(second.waitForServer(ros::Duration(30)));
  dr_strategy::ReachGoalImageGoal g;
  g.goal = goalImage(3);
  g.max_steps = 100000;
  g.reach_distance = -1;
  first.sendGoal(g);
  ros::Duration(1.0).sleep();
  g.max_steps = 10;
  second.sendGoal(g);
  ASSERT_TRUE(first.waitForResult(ros::Duration(30)));
  EXPECT_EQ(first.getState(), actionlib::SimpleClientGoalState::PREEMPTED);
  ASSERT_TRUE(second.waitForResult(ros::Duration(30)));
  EXPECT_EQ(second.getState(), actionlib::SimpleClientGoalState::SUCCEEDED) << second.getState().getText();
  ASSERT_TRUE(second.getResult());
  EXPECT_EQ(second.getResult()->steps, 10);
}

TEST(AgentNode, PublishesLoadedCheckpointAndLandmarkImages) {
  ros::NodeHandle nh;
  std_msgs::StringConstPtr loaded;
  sensor_msgs::ImageConstPtr lm;
  auto s1 = nh.subscribe<std_msgs::String>("/dr_strategy/loaded_checkpoint", 1,
                                           [&](const std_msgs::StringConstPtr& m) { loaded = m; });
  auto s2 = nh.subscribe<sensor_msgs::Image>("/dr_strategy/landmark_images", 1,
                                             [&](const sensor_msgs::ImageConstPtr& m) { lm = m; });
  for (int i = 0; i < 100 && (!loaded || !lm); ++i) ros::Duration(0.05).sleep();
  ASSERT_TRUE(loaded);
  EXPECT_NE(loaded->data.find("checkpoint.pt"), std::string::npos);
  ASSERT_TRUE(lm);
  EXPECT_EQ(lm->encoding, "rgb8");
  EXPECT_GT(lm->width, 0u);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_agent_node");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}

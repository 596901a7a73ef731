// rostest: the simulator node's services, topics and tf, as a client node sees them.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include <image_transport/image_transport.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include "dr_strategy/EvalGoals.h"
#include "dr_strategy/RenderGoal.h"
#include "dr_strategy/Reset.h"
#include "dr_strategy/Step.h"

namespace {

template <typename Srv>
Srv call(const std::string& name, Srv srv = Srv()) {
  EXPECT_TRUE(ros::service::waitForService(name, ros::Duration(30))) << name;
  EXPECT_TRUE(ros::service::call(name, srv)) << name;
  return srv;
}

dr_strategy::Step step(float a0, float a1) {
  dr_strategy::Step s;
  s.request.action = {a0, a1};
  return call("/simulator/step", s);
}

}  // namespace

TEST(SimulatorNode, StepAnswersWithAnRgb8ImageOfTheRightSize) {
  call<dr_strategy::Reset>("/simulator/reset");
  dr_strategy::Step s = step(1.0f, 0.0f);
  ASSERT_TRUE(s.response.success) << s.response.message;
  const auto& img = s.response.observation.image;
  EXPECT_EQ(img.width, 64u);
  EXPECT_EQ(img.height, 64u);
  EXPECT_EQ(img.encoding, "rgb8");
  EXPECT_EQ(img.step, 64u * 3u);
  EXPECT_EQ(img.data.size(), 64u * 64u * 3u);
  EXPECT_NEAR(s.response.observation.pose.x, 3.5, 1e-6);
  EXPECT_EQ(s.response.observation.step, 1u);
}

TEST(SimulatorNode, BadActionsAreRefusedAndChangeNothing) {
  call<dr_strategy::Reset>("/simulator/reset");
  double x = step(1.0f, 0.0f).response.observation.pose.x;
  for (auto bad : std::vector<std::vector<float>>{{1.0f}, {1.0f, 0.0f, 0.0f}, {NAN, 0.0f}, {0.0f, 2.0f}}) {
    dr_strategy::Step s;
    s.request.action = bad;
    s = call("/simulator/step", s);
    EXPECT_FALSE(s.response.success);
    EXPECT_FALSE(s.response.message.empty());
  }
  dr_strategy::Step s = step(0.0f, 0.0f);
  ASSERT_TRUE(s.response.success);
  EXPECT_DOUBLE_EQ(s.response.observation.pose.x, x);
  EXPECT_EQ(s.response.observation.step, 2u);
}

TEST(SimulatorNode, PublishesCameraInfoTfAndMarkers) {
  ros::NodeHandle nh;
  // Through image_transport, as a camera client subscribes: image and camera_info in pairs.
  image_transport::ImageTransport it(nh);
  sensor_msgs::ImageConstPtr image;
  sensor_msgs::CameraInfoConstPtr info;
  visualization_msgs::MarkerArrayConstPtr markers;
  auto s1 = it.subscribeCamera("/camera/image_raw", 1,
                               [&](const sensor_msgs::ImageConstPtr& i, const sensor_msgs::CameraInfoConstPtr& m) {
                                 image = i;
                                 info = m;
                               });
  auto s2 = nh.subscribe<visualization_msgs::MarkerArray>(
      "/world_markers", 1, [&](const visualization_msgs::MarkerArrayConstPtr& m) { markers = m; });
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  ros::Duration(0.5).sleep();
  for (int i = 0; i < 50 && (!info || !markers || !buffer.canTransform("map", "camera_optical", ros::Time(0))); ++i) {
    step(0.5f, 0.2f);
    ros::spinOnce();
    ros::Duration(0.05).sleep();
  }
  ASSERT_TRUE(info);
  ASSERT_TRUE(image);
  EXPECT_EQ(info->width, 64u);
  EXPECT_EQ(image->width, info->width);
  EXPECT_EQ(image->encoding, "rgb8");
  EXPECT_EQ(image->header.stamp, info->header.stamp);
  EXPECT_EQ(info->header.frame_id, "camera_optical");
  ASSERT_TRUE(markers);  // latched
  EXPECT_GT(markers->markers.size(), 36u);  // 4 floors + 36 boxes + walls + goals
  ASSERT_TRUE(buffer.canTransform("map", "camera_optical", ros::Time(0)));
  auto t = buffer.lookupTransform("map", "base_link", ros::Time(0));
  EXPECT_GT(t.transform.translation.x, 0.0);
}

TEST(SimulatorNode, EvalGoalsAndRenderGoal) {
  auto goals = call<dr_strategy::EvalGoals>("/simulator/eval_goals");
  ASSERT_EQ(goals.response.goals.size(), 8u);
  EXPECT_EQ(goals.response.step_limit, 1000);
  EXPECT_EQ(goals.response.trials, 3);
  EXPECT_DOUBLE_EQ(goals.response.position_l1, 0.1);
  EXPECT_EQ(goals.response.goals[0].image.data.size(), 64u * 64u * 3u);

  dr_strategy::RenderGoal r;
  r.request.goal_index = 3;
  r = call("/simulator/render_goal", r);
  ASSERT_TRUE(r.response.success) << r.response.message;
  EXPECT_EQ(r.response.image.data, goals.response.goals[3].image.data);
  r.request.goal_index = 99;
  r = call("/simulator/render_goal", r);
  EXPECT_FALSE(r.response.success);
  EXPECT_NE(r.response.message.find("out of range"), std::string::npos);
  r.request.goal_index = -1;
  r.request.pose = goals.response.goals[3].pose;
  r = call("/simulator/render_goal", r);
  ASSERT_TRUE(r.response.success);
  EXPECT_EQ(r.response.image.data, goals.response.goals[3].image.data);
}

TEST(SimulatorNode, RenderGoalRefusesPosesInsideWallsOrOutsideTheWorld) {
  dr_strategy::RenderGoal r;
  r.request.goal_index = -1;
  for (auto [x, y] : std::vector<std::pair<double, double>>{{15.0, 2.5}, {-4.0, 2.5}, {2.5, 1000.0}}) {
    r.request.pose.x = x;
    r.request.pose.y = y;
    r = call("/simulator/render_goal", r);
    EXPECT_FALSE(r.response.success) << x << ", " << y;
    EXPECT_NE(r.response.message.find("inside a wall or outside the world"), std::string::npos)
        << r.response.message;
    EXPECT_TRUE(r.response.image.data.empty());
  }
}

TEST(SimulatorNode, ResetNearAGoalStartsThereAndRefusesBadRequests) {
  auto goals = call<dr_strategy::EvalGoals>("/simulator/eval_goals");
  dr_strategy::Reset r;
  r.request.seed = 4;
  r.request.near_radius = 3.0;
  r.request.near_goal = 5;
  r = call("/simulator/reset", r);
  ASSERT_TRUE(r.response.success) << r.response.message;
  const auto& p = r.response.observation.pose;
  const auto& g = goals.response.goals[5].pose;
  EXPECT_NEAR(std::hypot(p.x - g.x, p.y - g.y), 3.0, 1e-6);
  EXPECT_TRUE(r.response.observation.is_first);
  // The next step starts from there; the same request gives the same place.
  EXPECT_NEAR(step(0.0f, 0.0f).response.observation.pose.x, p.x, 1e-9);
  dr_strategy::Reset again = r;
  again = call("/simulator/reset", again);
  EXPECT_DOUBLE_EQ(again.response.observation.pose.x, p.x);
  EXPECT_DOUBLE_EQ(again.response.observation.pose.y, p.y);
  for (auto [radius, goal] : std::vector<std::pair<double, int>>{{3.0, 8}, {3.0, -1}, {-1.0, 0}, {NAN, 0}, {60.0, 0}}) {
    dr_strategy::Reset bad;
    bad.request.near_radius = radius;
    bad.request.near_goal = goal;
    bad = call("/simulator/reset", bad);
    EXPECT_FALSE(bad.response.success) << radius << " " << goal;
    EXPECT_FALSE(bad.response.message.empty());
  }
  // Without a radius: the world's start, as before.
  auto start = call<dr_strategy::Reset>("/simulator/reset");
  EXPECT_DOUBLE_EQ(start.response.observation.pose.x, 2.5);
}

// Random and adversarial requests to ~step and ~render_goal: each is answered (success or a
// reason) and the node keeps serving.
TEST(SimulatorNode, RandomRequestsAreAnsweredAndTheNodeKeepsServing) {
  std::mt19937 rng(15);
  const std::vector<float> specials = {NAN, INFINITY, -INFINITY, 1e30f, -1e30f, 0.0f, 1.0f, -1.0f, 1.0001f};
  auto value = [&] {
    return rng() % 2 ? specials[rng() % specials.size()] : std::uniform_real_distribution<float>(-40, 40)(rng);
  };
  // Persistent connections: 300 calls without 300 master lookups, which under a loaded machine
  // failed once in a CI run (a call returned false with the node still serving).
  ros::NodeHandle nh;
  auto step_client = nh.serviceClient<dr_strategy::Step>("/simulator/step", true);
  auto render_client = nh.serviceClient<dr_strategy::RenderGoal>("/simulator/render_goal", true);
  for (int i = 0; i < 150; ++i) {
    dr_strategy::Step s;
    s.request.action.resize(rng() % 2 ? 2 : rng() % 6);
    for (auto& a : s.request.action) a = value();
    ASSERT_TRUE(step_client.call(s)) << "step call " << i;
    if (!s.response.success) EXPECT_FALSE(s.response.message.empty());
    dr_strategy::RenderGoal r;
    r.request.goal_index = static_cast<int>(rng() % 12) - 3;
    r.request.pose.x = value();
    r.request.pose.y = value();
    r.request.pose.theta = value();
    r.request.joints.resize(rng() % 4);
    for (auto& j : r.request.joints) j = value();
    ASSERT_TRUE(render_client.call(r)) << "render_goal call " << i;
    if (r.response.success)
      EXPECT_EQ(r.response.image.data.size(), 64u * 64u * 3u);
    else
      EXPECT_FALSE(r.response.message.empty());
  }
  call<dr_strategy::Reset>("/simulator/reset");
  EXPECT_TRUE(step(0.0f, 0.0f).response.success);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_simulator_node");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}

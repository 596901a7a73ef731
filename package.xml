<?xml version="1.0"?>
<package format="3">
  <name>dr_strategy</name>
  <version>0.1.0</version>
  <description>
    Dr. Strategy (ICML 2024) on ROS 1: a model-based goal-image navigation agent with latent
    landmarks, and the rooms, maze and kitchen worlds it was evaluated on.
  </description>
  <maintainer email="dev@dr-strategy.invalid">dr_strategy developers</maintainer>
  <license>MIT</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>rosbag</depend>
  <depend>actionlib</depend>
  <depend>image_transport</depend>
  <depend>actionlib_msgs</depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <build_depend>nlohmann-json-dev</build_depend>

  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
</package>

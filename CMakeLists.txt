cmake_minimum_required(VERSION 3.16)
project(dr_strategy CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# The layers under core/, sim/, learn/, agent/ must not know ROS: refuse to configure otherwise.
include(${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake)
drs_check_layers(${PROJECT_SOURCE_DIR})

set(DRS_ROS_DEPS roscpp std_msgs std_srvs sensor_msgs geometry_msgs nav_msgs visualization_msgs
    rosgraph_msgs diagnostic_msgs tf2 tf2_ros rosbag actionlib actionlib_msgs)
find_package(catkin REQUIRED COMPONENTS ${DRS_ROS_DEPS} message_generation)

add_message_files(FILES Observation.msg Goal.msg Experience.msg)
add_service_files(FILES Step.srv Reset.srv Observe.srv RenderGoal.srv EvalGoals.srv ReachGoalImage.srv)
add_action_files(FILES ReachGoalImage.action)
generate_messages(DEPENDENCIES std_msgs sensor_msgs geometry_msgs actionlib_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES drs_core drs_sim drs_node_common
  CATKIN_DEPENDS ${DRS_ROS_DEPS} image_transport message_runtime)

find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# Debian's per-module OpenCV -dev packages ship no CMake config (libopencv-dev pulls in all of
# OpenCV): find the three modules we use directly.
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(m core imgproc imgcodecs)
  find_library(OPENCV_${m}_LIB opencv_${m} REQUIRED)
  add_library(opencv_${m} UNKNOWN IMPORTED)
  set_target_properties(opencv_${m} PROPERTIES IMPORTED_LOCATION ${OPENCV_${m}_LIB}
    INTERFACE_INCLUDE_DIRECTORIES ${OPENCV_INCLUDE_DIR})
endforeach()
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(urdfdom REQUIRED)
find_package(Threads REQUIRED)

set(DRS_WARN -Wall -Wextra -Wno-unused-parameter)

# ---- core: types, Env interface, config helpers, images (no ROS, no torch) ----
add_library(drs_core
  src/core/atomic_file.cpp
  src/core/collect.cpp
  src/core/env.cpp
  src/core/eval_report.cpp
  src/core/process.cpp
  src/core/image.cpp
  src/core/yaml_util.cpp
  src/core/progress.cpp
  src/core/plot.cpp
  src/core/curves.cpp
  src/core/replay.cpp
  src/core/run_dir.cpp
  src/core/stop_signals.cpp)
target_include_directories(drs_core PUBLIC include)
target_compile_options(drs_core PRIVATE ${DRS_WARN})
target_link_libraries(drs_core PUBLIC Eigen3::Eigen yaml-cpp opencv_core opencv_imgproc opencv_imgcodecs
  PRIVATE nlohmann_json::nlohmann_json)
set_target_properties(drs_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# ---- sim: worlds, ODE physics, OSMesa rendering ----
add_library(drs_sim
  src/sim/world_spec.cpp
  src/sim/gl_context.cpp
  src/sim/renderer.cpp
  src/sim/physics.cpp
  src/sim/world_env.cpp
  src/sim/rooms_env.cpp
  src/sim/maze_env.cpp
  src/sim/kitchen_model.cpp
  src/sim/kitchen_physics.cpp
  src/sim/kitchen_env.cpp
  src/sim/primitive_renderer.cpp
  src/sim/make_env.cpp
  src/sim/map.cpp)
target_compile_options(drs_sim PRIVATE ${DRS_WARN})
target_compile_definitions(drs_sim PUBLIC dDOUBLE)
target_link_libraries(drs_sim PUBLIC drs_core PRIVATE PkgConfig::ODE PkgConfig::OSMESA ${urdfdom_LIBRARIES})
target_include_directories(drs_sim PRIVATE ${urdfdom_INCLUDE_DIRS})
set_target_properties(drs_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_definitions(drs_sim PUBLIC DRS_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds")

# ---- learn + agent (libtorch); defined in their own file ----
include(${PROJECT_SOURCE_DIR}/cmake/learn.cmake)
include(${PROJECT_SOURCE_DIR}/cmake/agent.cmake)

# ---- drs: the ROS-free command-line tool (src/tools/) ----
# Commands of core + sim, of learn (collect, train-wm, bench wm; torch behind learn/wm_tools.hpp)
# and of the agent, declared in commands.hpp and listed with their usage in drs.cpp.
add_executable(drs src/tools/drs.cpp src/tools/cmd_render.cpp src/tools/cmd_bench_sim.cpp src/tools/cmd_replay.cpp
  src/tools/cmd_plot.cpp src/tools/cmd_collect.cpp src/tools/cmd_train_wm.cpp src/tools/cmd_bench_wm.cpp
  src/tools/cmd_agent.cpp src/tools/cmd_fidelity.cpp)
target_compile_options(drs PRIVATE ${DRS_WARN})
target_link_libraries(drs PRIVATE drs_sim drs_learn drs_train)

# ---- node layer: ROS conversions and nodes ----
# drs_node_common: message conversions (core only); drs_node_sim: the simulator node (sim, never
# torch); drs_node_agent: RosEnv, the dr_strategy and trainer nodes (agent, never ODE/OSMesa).
add_library(drs_node_common src/node/conversions.cpp src/node/ros_env.cpp src/node/params.cpp)
target_include_directories(drs_node_common PUBLIC include ${catkin_INCLUDE_DIRS})
target_compile_options(drs_node_common PRIVATE ${DRS_WARN})
target_link_libraries(drs_node_common PUBLIC drs_core ${catkin_LIBRARIES})
add_dependencies(drs_node_common ${PROJECT_NAME}_generate_messages_cpp)
set(DRS_NODE_TARGETS drs_node_common)

# The camera goes out through image_transport (only the simulator publishes images).
find_package(image_transport REQUIRED)
add_library(drs_node_sim src/node/simulator_node.cpp)
target_compile_options(drs_node_sim PRIVATE ${DRS_WARN})
target_include_directories(drs_node_sim PUBLIC ${image_transport_INCLUDE_DIRS})
target_link_libraries(drs_node_sim PUBLIC drs_node_common drs_sim ${image_transport_LIBRARIES})
list(APPEND DRS_NODE_TARGETS drs_node_sim)

add_executable(simulator src/node/simulator_main.cpp)
target_link_libraries(simulator PRIVATE drs_node_sim)
add_executable(save_goals src/node/save_goals_main.cpp)
target_link_libraries(save_goals PRIVATE drs_node_common)
# eval_goals: a client of the simulator and dr_strategy (draws the map PNG with the sim's renderer).
add_executable(eval_goals src/node/eval_goals_main.cpp)
target_compile_options(eval_goals PRIVATE ${DRS_WARN})
target_link_libraries(eval_goals PRIVATE drs_node_common drs_sim)
list(APPEND DRS_NODE_TARGETS simulator save_goals eval_goals)

add_library(drs_node_agent src/node/agent_node.cpp src/node/agent_node_params.cpp src/node/agent_viz.cpp
  src/node/trainer_node.cpp src/node/bag_reader.cpp)
target_compile_options(drs_node_agent PRIVATE ${DRS_WARN})
target_link_libraries(drs_node_agent PUBLIC drs_node_common drs_agent)
add_executable(dr_strategy_node src/node/agent_main.cpp)
set_target_properties(dr_strategy_node PROPERTIES OUTPUT_NAME dr_strategy)
target_link_libraries(dr_strategy_node PRIVATE drs_node_agent)
add_executable(trainer src/node/trainer_main.cpp)
target_link_libraries(trainer PRIVATE drs_node_agent)
add_executable(bench_reach bench/bench_reach.cpp)
target_compile_options(bench_reach PRIVATE ${DRS_WARN})
target_link_libraries(bench_reach PRIVATE drs_node_agent drs_sim)
list(APPEND DRS_NODE_TARGETS drs_node_agent dr_strategy_node trainer)

add_executable(bench_step_service bench/bench_step_service.cpp)
target_link_libraries(bench_step_service PRIVATE ${catkin_LIBRARIES})
target_include_directories(bench_step_service PRIVATE ${catkin_INCLUDE_DIRS})
add_dependencies(bench_step_service ${PROJECT_NAME}_generate_messages_cpp)

# ---- tests: plain gtest registered with ctest; rostests through ctest too ----
if(CATKIN_ENABLE_TESTING)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)

  add_test(NAME layer_check COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}
           -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake)

  function(drs_gtest name)
    add_executable(${name} ${ARGN})
    target_compile_options(${name} PRIVATE ${DRS_WARN})
    target_link_libraries(${name} PRIVATE GTest::gtest_main)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
      PROPERTIES ENVIRONMENT "DRS_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endfunction()

  drs_gtest(test_core test/core/test_image.cpp test/core/test_yaml_util.cpp test/core/test_progress.cpp
    test/core/test_eval_report.cpp test/core/test_process.cpp test/core/test_curves.cpp)
  target_link_libraries(test_core PRIVATE drs_core)
  drs_gtest(test_replay test/core/test_replay.cpp test/core/test_run_dir.cpp)
  target_link_libraries(test_replay PRIVATE drs_core)
  # The drs tool's argument parser (src/tools/args.hpp, header only).
  drs_gtest(test_tools test/tools/test_args.cpp test/tools/test_cmd_replay.cpp src/tools/cmd_replay.cpp
    src/tools/cmd_collect.cpp)
  target_include_directories(test_tools PRIVATE src/tools)
  target_link_libraries(test_tools PRIVATE drs_core drs_sim)
  drs_gtest(test_sim test/sim/test_world_spec.cpp test/sim/test_rooms.cpp test/sim/test_maze.cpp
            test/sim/test_renderer.cpp test/sim/test_kitchen.cpp test/sim/test_collect.cpp)
  target_link_libraries(test_sim PRIVATE drs_sim)
  drs_learn_tests()
  drs_agent_tests()
  # kill -9, SIGINT and SIGTERM of drs train (tiny preset): the run directory stays consistent.
  add_test(NAME fault_injection COMMAND ${PROJECT_SOURCE_DIR}/test/agent/fault_injection.sh $<TARGET_FILE:drs>)
  set_tests_properties(fault_injection PROPERTIES TIMEOUT 240)
  # The message conversions, fuzzed (plain gtest: messages are structs, no roscore).
  drs_gtest(test_conversions test/node/test_conversions.cpp)
  target_link_libraries(test_conversions PRIVATE drs_node_common)
  # rostest nodes (gtest inside a ROS node) and their launch files.
  add_executable(test_simulator_node test/node/test_simulator_node.cpp)
  target_link_libraries(test_simulator_node PRIVATE drs_node_common ${image_transport_LIBRARIES} GTest::gtest)
  add_dependencies(test_simulator_node ${PROJECT_NAME}_generate_messages_cpp)
  add_test(NAME rostest_simulator
           COMMAND rostest ${PROJECT_SOURCE_DIR}/test/node/simulator.test)
  set_tests_properties(rostest_simulator PROPERTIES TIMEOUT 120)
  add_executable(test_kitchen_node test/node/test_kitchen_node.cpp)
  target_link_libraries(test_kitchen_node PRIVATE ${catkin_LIBRARIES} GTest::gtest)
  target_include_directories(test_kitchen_node PRIVATE ${catkin_INCLUDE_DIRS})
  add_dependencies(test_kitchen_node ${PROJECT_NAME}_generate_messages_cpp)
  add_test(NAME rostest_kitchen COMMAND rostest ${PROJECT_SOURCE_DIR}/test/node/kitchen.test)
  set_tests_properties(rostest_kitchen PROPERTIES TIMEOUT 120)
  # The dr_strategy node and the trainer (tiny preset, four_rooms at 16x16).
  add_executable(test_agent_node test/node/test_agent_node.cpp)
  target_compile_options(test_agent_node PRIVATE ${DRS_WARN})
  target_link_libraries(test_agent_node PRIVATE ${catkin_LIBRARIES} GTest::gtest)
  target_include_directories(test_agent_node PRIVATE ${catkin_INCLUDE_DIRS})
  add_dependencies(test_agent_node ${PROJECT_NAME}_generate_messages_cpp)
  add_test(NAME rostest_agent COMMAND ${PROJECT_SOURCE_DIR}/test/node/agent_test.sh $<TARGET_FILE:bench_reach>)
  set_tests_properties(rostest_agent PROPERTIES TIMEOUT 180)
  add_test(NAME rostest_bag_pipeline COMMAND ${PROJECT_SOURCE_DIR}/test/node/bag_pipeline.sh $<TARGET_FILE:bench_reach>)
  set_tests_properties(rostest_bag_pipeline PROPERTIES TIMEOUT 300)
  add_test(NAME rostest_launch_end COMMAND ${PROJECT_SOURCE_DIR}/test/node/launch_end.sh)
  set_tests_properties(rostest_launch_end PROPERTIES TIMEOUT 120)
  # fleet.launch: 3 actors and one trainer; per-sender replay streams, reloads, diagnostics.
  add_test(NAME rostest_fleet COMMAND ${PROJECT_SOURCE_DIR}/test/node/fleet.sh $<TARGET_FILE:drs>)
  set_tests_properties(rostest_fleet PROPERTIES TIMEOUT 300)
endif()

install(TARGETS drs drs_core drs_sim drs_learn drs_agent drs_train ${DRS_NODE_TARGETS}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})
install(DIRECTORY worlds launch config rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

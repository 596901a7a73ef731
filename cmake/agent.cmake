# agent layer (libtorch), src/agent/ only, as two libraries: the agent and its training loop over
# any Env (drs_agent: learn + core, no sim, so the agent node never links ODE or OSMesa), and
# training and evaluation over the simulated worlds (drs_train: agent + sim, for the drs tool;
# agent/learner.hpp, agent/train_achiever.hpp).

add_library(drs_agent
  ${PROJECT_SOURCE_DIR}/src/agent/config.cpp
  ${PROJECT_SOURCE_DIR}/src/agent/agent.cpp
  ${PROJECT_SOURCE_DIR}/src/agent/highway.cpp
  ${PROJECT_SOURCE_DIR}/src/agent/routes.cpp
  ${PROJECT_SOURCE_DIR}/src/agent/explorer.cpp
  ${PROJECT_SOURCE_DIR}/src/agent/achiever.cpp
  ${PROJECT_SOURCE_DIR}/src/agent/strategy.cpp
  ${PROJECT_SOURCE_DIR}/src/agent/episode_runner.cpp
  ${PROJECT_SOURCE_DIR}/src/agent/goal_server.cpp
  ${PROJECT_SOURCE_DIR}/src/agent/landmark_poses.cpp
  ${PROJECT_SOURCE_DIR}/src/agent/run_dir.cpp
  ${PROJECT_SOURCE_DIR}/src/agent/train_loop.cpp)
target_compile_options(drs_agent PRIVATE ${DRS_WARN})
target_link_libraries(drs_agent PUBLIC drs_learn)
set_target_properties(drs_agent PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_precompile_headers(drs_agent PRIVATE <torch/torch.h>)
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/agent/config.cpp ${PROJECT_SOURCE_DIR}/src/agent/train_loop.cpp
  ${PROJECT_SOURCE_DIR}/src/agent/episode_runner.cpp ${PROJECT_SOURCE_DIR}/src/agent/goal_server.cpp
  ${PROJECT_SOURCE_DIR}/src/agent/run_dir.cpp ${PROJECT_SOURCE_DIR}/src/agent/landmark_poses.cpp
  PROPERTIES SKIP_PRECOMPILE_HEADERS ON)

add_library(drs_train ${PROJECT_SOURCE_DIR}/src/agent/learner.cpp ${PROJECT_SOURCE_DIR}/src/agent/train_achiever.cpp)
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/agent/train_achiever.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
target_compile_options(drs_train PRIVATE ${DRS_WARN})
target_link_libraries(drs_train PUBLIC drs_agent drs_sim)

function(drs_agent_tests)
  drs_gtest(test_agent
    ${PROJECT_SOURCE_DIR}/test/agent/test_agent.cpp
    ${PROJECT_SOURCE_DIR}/test/agent/test_episode_runner.cpp
    ${PROJECT_SOURCE_DIR}/test/agent/test_goal_server.cpp
    ${PROJECT_SOURCE_DIR}/test/agent/test_strategy.cpp
    ${PROJECT_SOURCE_DIR}/test/agent/test_routes.cpp
    ${PROJECT_SOURCE_DIR}/test/agent/test_learning.cpp
    ${PROJECT_SOURCE_DIR}/test/agent/test_train_loop.cpp)
  target_link_libraries(test_agent PRIVATE drs_train)
  target_precompile_headers(test_agent PRIVATE <torch/torch.h>)
endfunction()

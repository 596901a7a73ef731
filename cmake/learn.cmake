# learn layer (libtorch): world model, layers, checkpoints; included by CMakeLists.txt after
# drs_core exists. Defines drs_learn (src/learn/ only) and drs_learn_tests() for its gtests.

# Debian's libtorch-dev installs TorchConfig.cmake; it appends flags we do not want globally.
find_package(Torch REQUIRED)

set(DRS_LEARN_SOURCES
  ${PROJECT_SOURCE_DIR}/src/learn/config.cpp
  ${PROJECT_SOURCE_DIR}/src/learn/fidelity.cpp)
set(DRS_LEARN_TORCH_SOURCES
  ${PROJECT_SOURCE_DIR}/src/learn/layers.cpp
  ${PROJECT_SOURCE_DIR}/src/learn/rssm.cpp
  ${PROJECT_SOURCE_DIR}/src/learn/world_model.cpp
  ${PROJECT_SOURCE_DIR}/src/learn/optim.cpp
  ${PROJECT_SOURCE_DIR}/src/learn/random.cpp
  ${PROJECT_SOURCE_DIR}/src/learn/checkpoint.cpp
  ${PROJECT_SOURCE_DIR}/src/learn/wm_trainer.cpp
  ${PROJECT_SOURCE_DIR}/src/learn/wm_tools.cpp
  ${PROJECT_SOURCE_DIR}/src/learn/fidelity_torch.cpp
  ${PROJECT_SOURCE_DIR}/src/learn/actor_critic.cpp
  ${PROJECT_SOURCE_DIR}/src/learn/landmarks.cpp
  ${PROJECT_SOURCE_DIR}/src/learn/explore.cpp)

add_library(drs_learn ${DRS_LEARN_SOURCES} ${DRS_LEARN_TORCH_SOURCES})
target_include_directories(drs_learn PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_options(drs_learn PRIVATE ${DRS_WARN})
# OpenMP: per-thread intra-op thread counts (learn/random.hpp); torch itself runs on libgomp.
find_package(OpenMP REQUIRED)
target_link_libraries(drs_learn PUBLIC drs_core ${TORCH_LIBRARIES} PRIVATE OpenMP::OpenMP_CXX)
set_target_properties(drs_learn PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_definitions(drs_learn PRIVATE DRS_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
# One TU with <torch/torch.h> costs ~15 s; share the parse through a precompiled header.
target_precompile_headers(drs_learn PRIVATE <torch/torch.h>)
set_source_files_properties(${DRS_LEARN_SOURCES} PROPERTIES SKIP_PRECOMPILE_HEADERS ON)

# Tests of the learn layer (one binary, sharing drs_learn's PCH flags).
function(drs_learn_tests)
  drs_gtest(test_learn
    ${PROJECT_SOURCE_DIR}/test/learn/test_config.cpp
    ${PROJECT_SOURCE_DIR}/test/learn/test_layers.cpp
    ${PROJECT_SOURCE_DIR}/test/learn/test_rssm.cpp
    ${PROJECT_SOURCE_DIR}/test/learn/test_world_model.cpp
    ${PROJECT_SOURCE_DIR}/test/learn/test_checkpoint.cpp
    ${PROJECT_SOURCE_DIR}/test/learn/test_wm_trainer.cpp
    ${PROJECT_SOURCE_DIR}/test/learn/test_fidelity.cpp
    ${PROJECT_SOURCE_DIR}/test/learn/test_actor_critic.cpp
    ${PROJECT_SOURCE_DIR}/test/learn/test_explore.cpp
    ${PROJECT_SOURCE_DIR}/test/learn/test_landmarks.cpp)
  target_link_libraries(test_learn PRIVATE drs_learn)
  target_compile_definitions(test_learn PRIVATE DRS_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_precompile_headers(test_learn PRIVATE <torch/torch.h>)
endfunction()

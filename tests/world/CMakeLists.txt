# World geometry: distances (dense-sampling and finite-difference oracles), the arm reach shell and base placement
# (brute-force grid search and a damped-least-squares IK oracle), the M-KMP out-of-demonstration measure.
wbl_add_gtest(world_test
  SOURCES distance_test.cpp arm_reach_test.cpp base_placement_test.cpp base_route_test.cpp demonstration_novelty_test.cpp
    wall_crossing_test.cpp
  LIBS wbl::fw_world)
target_include_directories(world_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# The measure on the shipped model file (parsed with the host learning tools' reader).
if(TARGET wbl::learning)
  wbl_add_gtest(world_model_test SOURCES shipped_novelty_test.cpp LIBS wbl::fw_world wbl::learning)
  target_include_directories(world_model_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/learning)
  target_compile_definitions(world_model_test PRIVATE WBL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# Callgrind probe for the instruction counts quoted in world/base_placement.hpp (a program, not a test).
add_executable(world_cost_probe world_cost_probe.cpp)
target_link_libraries(world_cost_probe PRIVATE wbl::fw_control wbl::fw_world wbl::build_options)
target_include_directories(world_cost_probe PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# World geometry: distances (dense-sampling and finite-difference oracles), the arm reach shell and base placement
# (brute-force grid search and a damped-least-squares IK oracle), the M-KMP out-of-demonstration measure.
wbl_add_gtest(world_test SOURCES distance_test.cpp arm_reach_test.cpp base_placement_test.cpp LIBS wbl::fw_world)
target_include_directories(world_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# The robot's path (host/rt ControlTick on the loop runner, host/robot RobotRun over the gateway protocol) against
# the simulator's runner: the same skill step gives the same run.
if(NOT TARGET wbl_robot)
  return()
endif()
wbl_add_gtest(robot_run_test SOURCES robot_run_test.cpp tick_replay_test.cpp LIBS wbl::robot LABELS slow TIMEOUT 900)
if(TARGET robot_run_test)
  target_compile_definitions(robot_run_test PRIVATE WBL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

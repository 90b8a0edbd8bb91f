# wbl::robot — `wbl run --hal socketcan`: the skill on the loop runner over the gateway's CAN link (host/rt
# ControlTick, host/gateway's SocketCAN HAL), with the run log and report of the simulator's runs.
if(NOT TARGET wbl_gateway_emu OR NOT TARGET wbl_rt_control OR NOT TARGET wbl_sim_run)
  return()
endif()
add_library(wbl_robot STATIC src/robot_run.cpp)
add_library(wbl::robot ALIAS wbl_robot)
target_include_directories(wbl_robot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wbl_robot PUBLIC wbl::rt_control wbl::sim_run wbl::gateway_emu PRIVATE wbl::build_options)

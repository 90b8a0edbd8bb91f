# wbl::io — bounded whole-file reads and checked writes (sim/io): the lowest layer that reads files from disk is the
# scenario runner (model files, scenarios), and the host tools above use it too; it needs no simulator, so it is built
# also when WBL_BUILD_SIM is OFF.
add_subdirectory(io)
if(NOT WBL_BUILD_SIM)
  return()
endif()

# wbl::sim — the host simulator (Box2D 2.4.1 base, kinematic or torque-driven arm, object, perception, HAL
# implementations). A clean library with a per-tick API: the scenario runner, the CAN gateway emulator and the
# benchmarks all drive it.
add_library(wbl_sim STATIC src/base_shaper.cpp src/simulator.cpp src/scenario.cpp src/scenario_perception.cpp
                           src/rigid_body_chain.cpp src/panda_inertial.cpp src/joint_friction.cpp src/arm_dynamics.cpp)
add_library(wbl::sim ALIAS wbl_sim)
target_include_directories(wbl_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wbl_sim PUBLIC wbl::hal wbl::fw_kinematics wbl::fw_dynamics wbl::fw_world wbl::fw_skill wbl::eigen box2d
                      PRIVATE wbl::build_options)

# wbl::sim_run — scenario files, the Algorithm-1 closed loop (firmware KMP + controller on the simulator), the
# per-tick log, summary and plots. Built only once the firmware components it wires together exist.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/run/CMakeLists.txt)
  add_subdirectory(plot)
  add_subdirectory(run)
endif()

# The torque-driven arm plant (sim/): rigid-body dynamics against Orocos KDL (test oracle only; Debian
# liborocos-kdl-dev), energy conservation, hold, limits, friction, payload, dynamic mode of the simulator.
if(NOT TARGET wbl_sim OR NOT WBL_TEST_ORACLES)  # aarch64 cross build: no arm64 Box2D or KDL
  return()
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(WBL_OROCOS_KDL_DYN REQUIRED IMPORTED_TARGET orocos-kdl)
wbl_add_gtest(arm_dynamics_test SOURCES rigid_body_chain_kdl_test.cpp arm_dynamics_test.cpp
  LIBS wbl::sim PkgConfig::WBL_OROCOS_KDL_DYN)
target_include_directories(arm_dynamics_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/tests/kinematics)

# The closed loop on the dynamic arm (needs wbl::sim_run: KMP + controller + model).
if(TARGET wbl_sim_run)
  wbl_add_gtest(dynamic_arm_closed_loop_test SOURCES dynamic_arm_closed_loop_test.cpp LIBS wbl::sim_run LABELS slow
                TIMEOUT 300)
  if(TARGET dynamic_arm_closed_loop_test)  # not built with WBL_SLOW_TESTS=OFF
    target_compile_definitions(dynamic_arm_closed_loop_test PRIVATE WBL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endif()

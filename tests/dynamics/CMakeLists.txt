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

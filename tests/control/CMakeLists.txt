# Control: gravity compensation (KDL RNE oracle), task stack and the controller step (closed-loop kinematic runs).
if(WBL_TEST_ORACLES)  # no arm64 KDL for the cross build (tools/ci/tiers/30-aarch64.sh)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(WBL_OROCOS_KDL_CTRL REQUIRED IMPORTED_TARGET orocos-kdl)
  wbl_add_gtest(gravity_test SOURCES gravity_test.cpp LIBS wbl::fw_dynamics PkgConfig::WBL_OROCOS_KDL_CTRL)
  target_include_directories(gravity_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/kinematics)
endif()
wbl_add_gtest(controller_test SOURCES controller_test.cpp control_parts_test.cpp LIBS wbl::fw_control)
target_include_directories(controller_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Velocity-damper collision rows (world distances, finite differences, closed-loop kinematic runs).
wbl_add_gtest(collision_rows_test SOURCES collision_rows_test.cpp LIBS wbl::fw_control)

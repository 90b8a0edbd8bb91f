# The firmware skill step: its configuration and skill file, the goal and gripper policies, the step itself.
wbl_add_gtest(skill_test SOURCES skill_file_test.cpp goal_policy_test.cpp gripper_policy_test.cpp skill_step_test.cpp reference_clock_test.cpp clock_schedule_test.cpp
  route_overlay_test.cpp
              LIBS wbl::fw_skill)
target_compile_definitions(skill_test PRIVATE WBL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET wbl_rt_control)
  target_link_libraries(skill_test PRIVATE wbl::rt_control)  # the synthetic task as a model (host/rt)
endif()
add_test(NAME skill_firmware_has_no_heap_or_exception_symbols
         COMMAND ${CMAKE_SOURCE_DIR}/tools/ci/check_firmware_symbols.sh ${CMAKE_NM} $<TARGET_FILE:wbl_fw_skill>)
set_tests_properties(skill_firmware_has_no_heap_or_exception_symbols PROPERTIES LABELS unit)

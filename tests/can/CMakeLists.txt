# CAN protocol, safety logic, SocketCAN HAL and gateway tests.
if(NOT TARGET wbl_hal_socketcan)
  return()
endif()
wbl_add_gtest(can_protocol_test SOURCES protocol_test.cpp dbc_test.cpp monitor_test.cpp client_test.cpp
              mutation_fuzz_test.cpp LIBS wbl::hal_socketcan)
target_compile_definitions(can_protocol_test PRIVATE WBL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(TARGET wbl_gateway_emu)
  wbl_add_gtest(can_link_text_test SOURCES link_text_test.cpp LIBS wbl::gateway_emu)
endif()
# Every shipped scenario through the protocol on the in-memory bus (no false plausibility alarms):
# tests/robot/robot_run_test.cpp, with the robot runner.

# Real-kernel vcan tests: label vcan (excluded from the native tier; tools/ci/tiers/20-vcan.sh runs them in UML).
wbl_add_gtest(can_vcan_test SOURCES vcan_socket_test.cpp LIBS wbl::hal_socketcan LABELS vcan TIMEOUT 120)
if(TARGET wbl_robot)
  wbl_add_gtest(can_vcan_pick_place_test SOURCES vcan_pick_place_test.cpp
                LIBS wbl::robot LABELS vcan TIMEOUT 600)
  if(TARGET can_vcan_pick_place_test)  # not built with WBL_VCAN_TESTS=OFF
    target_compile_definitions(can_vcan_pick_place_test PRIVATE WBL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endif()

# libFuzzer run of the decoder (clang; skipped with exit 77 where clang/libFuzzer is missing, required in CI).
add_test(NAME can_decoder_libfuzzer
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.sh ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/fuzz 30)
set_tests_properties(can_decoder_libfuzzer PROPERTIES LABELS slow SKIP_RETURN_CODE 77 TIMEOUT 400)

# The two-process CLI flow over vcan (wbl gateway + wbl run --hal socketcan), candump log, canplayer replay.
if(TARGET wbl AND TARGET can_vcan_test)
  add_test(NAME can_vcan_cli_two_process_and_replay
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vcan_cli_test.sh $<TARGET_FILE:wbl> $<TARGET_FILE:can_vcan_replay_check>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/vcan_cli)
  set_tests_properties(can_vcan_cli_two_process_and_replay PROPERTIES LABELS vcan SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
if(WBL_VCAN_TESTS)
  add_executable(can_vcan_replay_check vcan_replay_check.cpp)
  target_link_libraries(can_vcan_replay_check PRIVATE wbl::hal_socketcan wbl::build_options)
  wbl_test_sources_flags(can_vcan_replay_check)
endif()
wbl_add_gtest(can_vcan_fault_test SOURCES vcan_fault_test.cpp LIBS wbl::hal_socketcan LABELS vcan TIMEOUT 120)

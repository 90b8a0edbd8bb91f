wbl_add_gtest(rt_test SOURCES schedule_test.cpp histogram_test.cpp loop_runner_test.cpp triple_buffer_test.cpp
              posix_rt_test.cpp LIBS wbl::rt)
if(TARGET wbl_rt_control)
  wbl_add_gtest(rt_control_test SOURCES control_tick_test.cpp LIBS wbl::rt_control)
endif()
if(TARGET wbl_rt_callgrind)
  wbl_add_gtest(rt_callgrind_profile_test SOURCES callgrind_profile_test.cpp LIBS wbl_rt_callgrind)
endif()
if(TARGET wbl_sim_run)
  wbl_add_gtest(rt_scenario_tick_test SOURCES scenario_tick_test.cpp LIBS wbl::sim_run LABELS slow TIMEOUT 600)
  if(TARGET rt_scenario_tick_test)  # not built with WBL_SLOW_TESTS=OFF
    target_compile_definitions(rt_scenario_tick_test PRIVATE WBL_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/host/data/scenarios")
  endif()
endif()

# Per-tick instruction budget with callgrind: every shipped scenario through the simulator's
# runner, and the production robot tick (async reactive update) on the synthetic task. Budgets: <= 100,000
# instructions per normal tick; <= 2,000,000 per tick that runs a reactive update inside it. The simulator's runner
# runs set_goal inside its (simulated, not real-time) tick, so its update ticks are reported, not limited; the robot
# tick runs it on a worker thread (AsyncReactiveReference), so all its ticks are normal ticks.
find_program(WBL_VALGRIND valgrind)
if(WBL_VALGRIND AND TARGET wbl_tick_budget)
  set(_cg ${PROJECT_SOURCE_DIR}/tools/ci/callgrind_budget.sh)
  add_test(NAME rt_callgrind_budget_synthetic_async
           COMMAND ${_cg} ${CMAKE_BINARY_DIR} --synthetic --async)
  set_tests_properties(rt_callgrind_budget_synthetic_async PROPERTIES LABELS "slow;callgrind" TIMEOUT 600
                       SKIP_RETURN_CODE 77)
  if(TARGET wbl_sim_run)
    file(GLOB _scenarios ${PROJECT_SOURCE_DIR}/host/data/scenarios/*.scn)
    foreach(_s IN LISTS _scenarios)
      get_filename_component(_n ${_s} NAME_WE)
      add_test(NAME rt_callgrind_budget_${_n} COMMAND ${_cg} ${CMAKE_BINARY_DIR} --scenario ${_s} --update-budget 0)
      set_tests_properties(rt_callgrind_budget_${_n} PROPERTIES LABELS "slow;callgrind" TIMEOUT 900
                           SKIP_RETURN_CODE 77)
    endforeach()
  endif()
endif()

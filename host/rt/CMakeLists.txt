# wbl::rt — the 1 kHz loop runner (pure scheduling logic + a thin Linux layer) and its programs.
add_library(wbl_rt STATIC src/schedule.cpp src/histogram.cpp src/loop_runner.cpp src/report.cpp src/posix_rt.cpp)
add_library(wbl::rt ALIAS wbl_rt)
target_include_directories(wbl_rt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wbl_rt PUBLIC wbl::hal PRIVATE wbl::build_options)
find_package(Threads REQUIRED)
target_link_libraries(wbl_rt PUBLIC Threads::Threads)

# wbl::rt_control — the production control tick (HAL + ReactiveReference + Controller) run by the loop runner.
# Built once the firmware components it wires together exist.
if(TARGET wbl_fw_skill)
  add_library(wbl_rt_control STATIC control/src/control_tick.cpp control/src/async_reference.cpp
            control/src/synthetic_task.cpp)
  add_library(wbl::rt_control ALIAS wbl_rt_control)
  target_include_directories(wbl_rt_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/control/include)
  target_link_libraries(wbl_rt_control PUBLIC wbl::rt wbl::fw_skill wbl::fw_kmp wbl::fw_control wbl::fw_kinematics PRIVATE wbl::build_options)
endif()

# wbl_rt_budget — deterministic closed loops to step tick by tick (synthetic task; shipped scenarios through the
# simulator's runner when it is built) and the callgrind output reader; wbl_tick_budget — per-tick callgrind
# instruction counts on selected ticks (tools/ci/callgrind_budget.sh).
if(TARGET wbl_rt_control)
  add_library(wbl_rt_callgrind STATIC budget/callgrind_profile.cpp)
  target_include_directories(wbl_rt_callgrind PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/budget)
  target_link_libraries(wbl_rt_callgrind PRIVATE wbl::build_options)
  add_library(wbl_rt_budget STATIC budget/synthetic_source.cpp budget/scenario_source.cpp)
  add_library(wbl::rt_budget ALIAS wbl_rt_budget)
  target_include_directories(wbl_rt_budget PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/budget)
  target_link_libraries(wbl_rt_budget PUBLIC wbl::rt_control wbl_rt_callgrind PRIVATE wbl::build_options)
  if(TARGET wbl_sim_run)
    target_link_libraries(wbl_rt_budget PUBLIC wbl::sim_run)
    target_compile_definitions(wbl_rt_budget PRIVATE WBL_HAVE_SIM_RUN=1)
  endif()
  add_executable(wbl_tick_budget budget/tick_budget.cpp)
  target_link_libraries(wbl_tick_budget PRIVATE wbl::rt_budget wbl::build_options)
endif()

# wbl_rt_loop — the loop runner on the real clock with the robot-PC setup and its histogram (ACCEPTANCE.md).
if(TARGET wbl_rt_budget)
  add_executable(wbl_rt_loop rt_loop_main.cpp)
  target_link_libraries(wbl_rt_loop PRIVATE wbl::rt_budget wbl::build_options)
endif()

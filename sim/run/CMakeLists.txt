# wbl::sim_run — scenario runs: Algorithm 1 (firmware ReactiveReference + Controller) in closed loop with the
# simulator, the per-tick log, summary and plots. Needs the kmp, control and model firmware components.
set(_wbl_sim_run_deps wbl_fw_kmp wbl_fw_control wbl_fw_model)
foreach(_d IN LISTS _wbl_sim_run_deps)
  if(NOT TARGET ${_d})
    message(STATUS "wbl::sim_run not built yet: firmware component ${_d} is missing")
    return()
  endif()
endforeach()
add_library(wbl_sim_run STATIC src/tick_log.cpp src/runner.cpp src/model_data.cpp src/report.cpp)
add_library(wbl::sim_run ALIAS wbl_sim_run)
target_include_directories(wbl_sim_run PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wbl_sim_run PUBLIC wbl::sim ${_wbl_sim_run_deps} PRIVATE wbl::plot wbl::io wbl::build_options)
target_compile_definitions(wbl_sim_run PRIVATE WBL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# wbl::sim_run — scenario runs: Algorithm 1 (firmware ReactiveReference + Controller) in closed loop with the
# simulator, the per-tick log, summary and plots. Needs the kmp, control and model firmware components.
set(_wbl_sim_run_deps wbl_fw_kmp wbl_fw_control wbl_fw_model wbl_fw_skill)
foreach(_d IN LISTS _wbl_sim_run_deps)
  if(NOT TARGET ${_d})
    message(STATUS "wbl::sim_run not built yet: firmware component ${_d} is missing")
    return()
  endif()
endforeach()
# The replay page's script and style (src/replay/replay.js, replay.css) become string literals in a generated source
# (re-generated when either changes).
set(_replay ${CMAKE_CURRENT_SOURCE_DIR}/src/replay)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_replay}/replay.js ${_replay}/replay.css
             ${_replay}/replay_assets.cpp.in)
file(READ ${_replay}/replay.js WBL_REPLAY_JS)
file(READ ${_replay}/replay.css WBL_REPLAY_CSS)
configure_file(${_replay}/replay_assets.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/replay_assets.cpp @ONLY)
add_library(wbl_sim_run STATIC src/tick_log.cpp src/init_text.cpp src/runner.cpp src/row_writer.cpp src/model_files.cpp src/report.cpp
            src/mcap_writer.cpp src/log_mcap.cpp src/replay_html.cpp ${CMAKE_CURRENT_BINARY_DIR}/replay_assets.cpp)
add_library(wbl::sim_run ALIAS wbl_sim_run)
target_include_directories(wbl_sim_run PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(wbl_sim_run PUBLIC wbl::sim ${_wbl_sim_run_deps} PRIVATE wbl::plot wbl::io wbl::build_options)
target_compile_definitions(wbl_sim_run PRIVATE WBL_SOURCE_DIR="${PROJECT_SOURCE_DIR}" WBL_VERSION="${PROJECT_VERSION}")

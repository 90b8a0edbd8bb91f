# wbl::campaign — seeded random scenarios (pick, reach, edge families) as .scn text, run exactly as `wbl run` runs
# one (wbl::sim_run), tallied against the acceptance of `wbl campaign`. Host only (std containers and threads).
if(NOT TARGET wbl_sim_run)
  message(STATUS "wbl::campaign not built: wbl::sim_run is missing")
  return()
endif()
add_library(wbl_campaign STATIC src/scenario_text.cpp src/workspace.cpp src/generator.cpp src/pick_cases.cpp
            src/reach_cases.cpp src/edge_cases.cpp src/case_runner.cpp src/tally.cpp src/campaign_json.cpp
            src/campaign_markdown.cpp)
add_library(wbl::campaign ALIAS wbl_campaign)
target_include_directories(wbl_campaign PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(wbl_campaign PUBLIC wbl::sim_run wbl::sim PRIVATE wbl::build_options)

# The run's files in the tools people open them with: log.mcap read back by the official MCAP reader (npm
# @mcap/core on Node.js) and compared with log.csv; replay.html in Debian's Chromium, headless (no npm package:
# cdp.js speaks the DevTools protocol over a pipe). Both use one run of the shipped pick-and-place (fixture), and the
# reader is installed into this build folder at test time from the committed package-lock.json (npm ci).
# mcap_writer_test: the writer's framing on a small file, read by hand.
if(TARGET wbl_sim_run)
  wbl_add_gtest(mcap_writer_test SOURCES mcap_writer_test.cpp LIBS wbl::sim_run)
endif()
if(NOT TARGET wbl)  # no simulator in this build (cross builds)
  return()
endif()
find_program(WBL_NODE NAMES node nodejs)
find_program(WBL_NPM npm)
find_program(WBL_CHROMIUM NAMES chromium chromium-browser)
if(NOT WBL_NODE OR NOT WBL_NPM OR NOT WBL_CHROMIUM)
  wbl_missing_dependency("report tests (tests/report)" "Node.js, npm or Chromium (nodejs, npm, chromium)")
  return()
endif()
set(_run ${CMAKE_CURRENT_BINARY_DIR}/run)
set(_node ${CMAKE_CURRENT_BINARY_DIR}/node)
configure_file(package.json ${_node}/package.json COPYONLY)
configure_file(package-lock.json ${_node}/package-lock.json COPYONLY)

add_test(NAME report_run_pick_and_place COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fixture.sh $<TARGET_FILE:wbl> ${_run})
set_tests_properties(report_run_pick_and_place PROPERTIES FIXTURES_SETUP wbl_report_run LABELS report TIMEOUT 300)
add_test(NAME report_npm_ci COMMAND ${WBL_NPM} ci --no-audit --no-fund WORKING_DIRECTORY ${_node})
set_tests_properties(report_npm_ci PROPERTIES FIXTURES_SETUP wbl_report_node LABELS report TIMEOUT 300)

add_test(NAME report_mcap_matches_csv_in_official_reader
         COMMAND ${WBL_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/mcap_reader_test.js ${_node}/node_modules ${_run})
set_tests_properties(report_mcap_matches_csv_in_official_reader PROPERTIES
                     FIXTURES_REQUIRED "wbl_report_run;wbl_report_node" LABELS report TIMEOUT 300)
add_test(NAME report_replay_draws_the_logged_robot_in_chromium
         COMMAND ${WBL_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/replay_browser_test.js ${WBL_CHROMIUM} ${_run}
                 ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(report_replay_draws_the_logged_robot_in_chromium PROPERTIES
                     FIXTURES_REQUIRED wbl_report_run LABELS report TIMEOUT 300)

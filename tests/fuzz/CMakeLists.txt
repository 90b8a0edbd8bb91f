# libFuzzer runs (clang, ASan + UBSan) of the host-side parsers of untrusted files, next to the CAN decoder's
# (tests/can/fuzz): the model file, the demonstration CSV, the scenario file. Each builds its harness from the
# sources listed here (add a parser's new dependencies to its list), seeds from corpus/<name> (and the shipped
# files), and runs for WBL_FUZZ_SECONDS (30 s) in the native CI tier; label slow like the decoder's run. Skipped with
# exit 77 where clang/libFuzzer is missing, required in CI.
set(WBL_FUZZ_SECONDS 30 CACHE STRING "Seconds each libFuzzer run of tests/fuzz takes")
set(_run ${CMAKE_CURRENT_SOURCE_DIR}/run_libfuzzer.sh)
set(_corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

# wbl_add_libfuzzer(<name> MAX_LEN <bytes> SEEDS <dirs...> SOURCES <files relative to the source dir...>)
function(wbl_add_libfuzzer name)
  cmake_parse_arguments(ARG "" "MAX_LEN" "SEEDS;SOURCES" ${ARGN})
  add_test(NAME ${name}_libfuzzer
           COMMAND ${_run} ${name} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/${name} ${WBL_FUZZ_SECONDS}
                   ${ARG_MAX_LEN} ${ARG_SEEDS} -- ${ARG_SOURCES})
  set_tests_properties(${name}_libfuzzer PROPERTIES LABELS slow SKIP_RETURN_CODE 77 TIMEOUT 400)
endfunction()

wbl_add_libfuzzer(model_fuzz MAX_LEN 12000 SEEDS ${_corpus}/model
  SOURCES tests/fuzz/model_fuzz.cpp firmware/src/model/model_parser.cpp firmware/src/model/crc32.cpp
          tools/learning/src/model_writer.cpp sim/io/src/file_io.cpp)
wbl_add_libfuzzer(demo_csv_fuzz MAX_LEN 4096 SEEDS ${_corpus}/demo_csv
  SOURCES tests/fuzz/demo_csv_fuzz.cpp tools/demos/src/demo_csv.cpp sim/io/src/file_io.cpp
          tools/learning/src/mapping.cpp)
wbl_add_libfuzzer(scenario_fuzz MAX_LEN 4096 SEEDS ${_corpus}/scenario ${PROJECT_SOURCE_DIR}/host/data/scenarios
  SOURCES tests/fuzz/scenario_fuzz.cpp sim/src/scenario.cpp firmware/src/skill/skill_config.cpp
          firmware/src/world/obstacle_map.cpp)

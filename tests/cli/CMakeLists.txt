# The `wbl` command line: every parsed option is in its command's --help, --version, help <command>, exit codes.
if(NOT TARGET wbl)
  return()
endif()
add_test(NAME cli_every_option_is_in_its_help
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:wbl> ${PROJECT_SOURCE_DIR} options)
add_test(NAME cli_version_help_and_exit_codes
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:wbl> ${PROJECT_SOURCE_DIR} basics)
add_test(NAME cli_run_refuses_bad_input_before_simulating
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:wbl> ${PROJECT_SOURCE_DIR} bad_input)
set_tests_properties(cli_every_option_is_in_its_help cli_version_help_and_exit_codes
                     cli_run_refuses_bad_input_before_simulating PROPERTIES LABELS unit TIMEOUT 120)

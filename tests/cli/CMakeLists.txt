# The `wbl` command line: every parsed option is in its command's --help, --version, help <command>, exit codes.
if(NOT TARGET wbl)
  return()
endif()
add_test(NAME cli_every_option_is_in_its_help
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:wbl> ${PROJECT_SOURCE_DIR} options)
add_test(NAME cli_version_help_and_exit_codes
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:wbl> ${PROJECT_SOURCE_DIR} basics)
set_tests_properties(cli_every_option_is_in_its_help cli_version_help_and_exit_codes PROPERTIES LABELS unit TIMEOUT 60)

# Style and static-analysis targets over firmware/ and hal/ (the top-level .clang-format and .clang-tidy):
#   check-format  clang-format --dry-run -Werror over the sources (tools/ci/check_format.sh)
#   format        rewrites them in place (tools/ci/check_format.sh --fix)
#   check-tidy    clang-tidy over their translation units in this build's compile_commands.json
#                 (tools/ci/check_tidy.sh; CMAKE_EXPORT_COMPILE_COMMANDS is on in the top-level CMakeLists.txt)
# The scripts find clang-format-14 / clang-tidy-14 themselves (tools/ci/install_deps.sh test installs them) and fail
# with a message when they are missing, so the targets exist on every configuration.
set(_wbl_ci ${PROJECT_SOURCE_DIR}/tools/ci)
add_custom_target(check-format
  COMMAND ${_wbl_ci}/check_format.sh
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  COMMENT "clang-format: firmware/ and hal/ against .clang-format"
  USES_TERMINAL VERBATIM)
add_custom_target(format
  COMMAND ${_wbl_ci}/check_format.sh --fix
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  COMMENT "clang-format -i: firmware/ and hal/"
  USES_TERMINAL VERBATIM)
add_custom_target(check-tidy
  COMMAND ${_wbl_ci}/check_tidy.sh ${PROJECT_BINARY_DIR}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  COMMENT "clang-tidy: firmware/ and hal/ translation units of ${PROJECT_BINARY_DIR}/compile_commands.json"
  USES_TERMINAL VERBATIM)
unset(_wbl_ci)

# Source-tree layout: nothing outside tests/ uses a header from tests/ (tools/ci/check_layout.sh), checked on this
# checkout and, to show that the check can fail, on a scratch tree with planted violations.
add_test(NAME layout_nothing_outside_tests_includes_tests
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layout_check_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/scratch)
set_tests_properties(layout_nothing_outside_tests_includes_tests PROPERTIES LABELS unit TIMEOUT 60)

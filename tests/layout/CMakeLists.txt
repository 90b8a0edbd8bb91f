# Source-tree layout: nothing outside tests/ uses a header from tests/ (tools/ci/check_layout.sh), checked on this
# checkout and, to show that the check can fail, on a scratch tree with planted violations.
add_test(NAME layout_nothing_outside_tests_includes_tests
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layout_check_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/scratch)
set_tests_properties(layout_nothing_outside_tests_includes_tests PROPERTIES LABELS unit TIMEOUT 60)
# firmware <- hal <- sim <- host/tools on includes and CMake links (tools/ci/check_dependency_direction.sh), checked
# on this checkout and on a copy of it with planted violations.
add_test(NAME layout_includes_and_links_follow_the_dependency_direction
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dependency_direction_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/direction_scratch)
set_tests_properties(layout_includes_and_links_follow_the_dependency_direction PROPERTIES LABELS unit TIMEOUT 120)

# Test suite. Each folder below tests/ with a CMakeLists.txt is one area (kmp, hqp, sim, can, ...), registered with
# wbl_add_gtest(). Labels let CI pick tiers: "unit" (default), "slow", "vcan" (needs a kernel vcan), "bench-smoke".
find_package(GTest QUIET)
if(NOT GTest_FOUND)
  wbl_missing_dependency("tests (tests/)" "GoogleTest (libgtest-dev)")
  return()
endif()

add_library(wbl_test_support STATIC support/alloc_guard.cpp)
add_library(wbl::test_support ALIAS wbl_test_support)
target_include_directories(wbl_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(wbl_test_support PUBLIC wbl::firmware GTest::gtest PRIVATE wbl::build_options)

include(GoogleTest)
# wbl_test_sources_flags(<target>): WBL_TEST_CXX_FLAGS (e.g. -O1) on the target's own sources under tests/ only,
# after the build type's flags (the last -O wins). Libraries under test (firmware, hal, sim, host) are separate
# targets and keep the build type's flags; a test that compiles a library source into itself keeps it too.
function(wbl_test_sources_flags target)
  if(NOT WBL_TEST_CXX_FLAGS)
    return()
  endif()
  get_target_property(_srcs ${target} SOURCES)
  foreach(_s IN LISTS _srcs)
    cmake_path(ABSOLUTE_PATH _s BASE_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} NORMALIZE OUTPUT_VARIABLE _abs)
    cmake_path(IS_PREFIX WBL_TESTS_DIR "${_abs}" NORMALIZE _in_tests)
    if(_in_tests)
      set_property(SOURCE ${_s} APPEND PROPERTY COMPILE_OPTIONS ${WBL_TEST_CXX_FLAGS})
    endif()
  endforeach()
endfunction()
set(WBL_TESTS_DIR ${CMAKE_CURRENT_SOURCE_DIR})
wbl_test_sources_flags(wbl_test_support)

# wbl_add_gtest(<name> SOURCES <files...> [LIBS <targets...>] [LABELS <labels...>] [TIMEOUT <s>])
# Builds one gtest executable linked with the malloc interposer (alloc_guard) and registers its tests with ctest.
function(wbl_add_gtest name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if("slow" IN_LIST ARG_LABELS AND NOT WBL_SLOW_TESTS)
    return()  # tier that never runs it (WBL_SLOW_TESTS=OFF): not built either
  endif()
  if("vcan" IN_LIST ARG_LABELS AND NOT WBL_VCAN_TESTS)
    return()  # same for the vcan label (WBL_VCAN_TESTS=OFF)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  wbl_test_sources_flags(${name})
  target_link_libraries(${name} PRIVATE wbl::test_support GTest::gtest_main wbl::build_options ${ARG_LIBS})
  if(CMAKE_CROSSCOMPILING_EMULATOR)
    target_compile_definitions(${name} PRIVATE WBL_TEST_EMULATED=1)  # run under qemu: tests may shrink their sizes
  endif()
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT})
endfunction()

add_subdirectory(support)
file(GLOB _wbl_test_dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT _wbl_test_dirs)
foreach(_d IN LISTS _wbl_test_dirs)
  if(NOT _d STREQUAL "support" AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_d}/CMakeLists.txt)
    add_subdirectory(${_d})
  endif()
endforeach()

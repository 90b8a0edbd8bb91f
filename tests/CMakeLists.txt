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
set(WBL_TESTS_DIR ${CMAKE_CURRENT_SOURCE_DIR})
# wbl_test_sources_flags(<target>): WBL_TEST_CXX_FLAGS (e.g. -O1) on the target's own sources under tests/ only,
# after the build type's flags (the last -O wins). Libraries under test (firmware, hal, sim, host) are separate
# targets and keep the build type's flags; a test that compiles a library source into itself keeps it too.
# With PCH: the target uses the test precompiled header (below) on its sources under tests/; a library source
# compiled into it is built as its library is, without the precompiled header and with the Eigen hook force-included.
function(wbl_test_sources_flags target)
  cmake_parse_arguments(ARG "PCH" "" "" ${ARGN})
  get_target_property(_srcs ${target} SOURCES)
  foreach(_s IN LISTS _srcs)
    cmake_path(ABSOLUTE_PATH _s BASE_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} NORMALIZE OUTPUT_VARIABLE _abs)
    cmake_path(IS_PREFIX WBL_TESTS_DIR "${_abs}" NORMALIZE _in_tests)
    if(_in_tests AND WBL_TEST_CXX_FLAGS)
      set_property(SOURCE ${_s} APPEND PROPERTY COMPILE_OPTIONS ${WBL_TEST_CXX_FLAGS})
    elseif(NOT _in_tests AND ARG_PCH)
      set_property(SOURCE ${_s} PROPERTY SKIP_PRECOMPILE_HEADERS ON)
      set_property(SOURCE ${_s} APPEND PROPERTY COMPILE_OPTIONS "SHELL:-include ${WBL_EIGEN_HOOK}")
    endif()
  endforeach()
endfunction()
wbl_test_sources_flags(wbl_test_support)

# The test precompiled header (support/test_pch.hpp: the Eigen hook, Eigen, GoogleTest and the standard headers most
# tests include), compiled once here and used by every wbl_add_gtest() target: parsing GoogleTest and Eigen is a
# large part of each test file's compile time. Built with the test sources' flags (WBL_TEST_CXX_FLAGS at target
# level, so the header's own compilation gets them too), as GCC uses a precompiled header only under the same options.
# Off by default; the sanitize preset turns it on. With the header, GCC 12 reports a false -Warray-bounds on a
# std::string concatenation in a test file built at -O1 (tests/dynamics/dynamic_arm_closed_loop_test.cpp), which
# -Werror (ci, aarch64) turns into an error; the sanitize preset builds the test sources at -O0, where that
# warning does not run. Under a ccache launcher leave it off: ccache needs sloppiness=pch_defines,time_macros for
# it, and the header holds its build tree's paths, so test objects would no longer be shared across build trees.
option(WBL_TEST_PCH "Precompile the common test headers (GoogleTest, Eigen) once for all test targets" OFF)
if(WBL_TEST_PCH)
  add_library(wbl_test_pch OBJECT support/test_pch.cpp)
  target_link_libraries(wbl_test_pch PRIVATE wbl::test_support GTest::gtest wbl::build_options)
  target_compile_options(wbl_test_pch PRIVATE ${WBL_TEST_CXX_FLAGS})
  set_target_properties(wbl_test_pch PROPERTIES WBL_EIGEN_HOOK_IN_PCH ON)
  target_precompile_headers(wbl_test_pch PRIVATE support/test_pch.hpp)
endif()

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
  if(WBL_TEST_PCH)
    set_target_properties(${name} PROPERTIES WBL_EIGEN_HOOK_IN_PCH ON)
    target_precompile_headers(${name} REUSE_FROM wbl_test_pch)
    wbl_test_sources_flags(${name} PCH)
  else()
    wbl_test_sources_flags(${name})
  endif()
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

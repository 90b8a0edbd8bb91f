cmake_minimum_required(VERSION 3.25)
project(wbl VERSION 0.1.0 DESCRIPTION "Reactive whole-body loco-manipulation controller" LANGUAGES CXX)

# ---- Options -------------------------------------------------------------------------------------------------------
option(WBL_FIRMWARE_ONLY "Build only the freestanding firmware library (bare-metal targets)" OFF)
option(WBL_BUILD_TESTS "Build the test suite" ON)
option(WBL_BUILD_BENCHMARKS "Build the benchmarks (Google Benchmark)" ON)
option(WBL_BUILD_SIM "Build the Box2D simulator (and the host programs that use it)" ON)
option(WBL_STRICT "Treat warnings as errors" OFF)
set(WBL_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address or undefined")
# Test oracles are host-only libraries (ALGLIB, Orocos KDL) with no arm64 build here: test areas that need one return
# early when this is OFF (preset aarch64; tools/ci/tiers/30-aarch64.sh).
option(WBL_TEST_ORACLES "Build the tests that need oracle libraries (ALGLIB, Orocos KDL)" ON)
# The CI tiers that exclude the `slow` label at run time (sanitize, aarch64) also skip building those tests: the
# native tier builds and runs all of them.
option(WBL_SLOW_TESTS "Build the tests labelled slow" ON)
# Likewise for the `vcan` label: only the vcan tier (on build/ci) runs those tests.
option(WBL_VCAN_TESTS "Build the tests labelled vcan" ON)
# Extra flags for the test suite's own sources (tests/), appended after the build type's: the ci preset compiles
# gtest files and oracles at -O1 (a fraction of -O3's compile time) while everything under test keeps -O3.
set(WBL_TEST_CXX_FLAGS "" CACHE STRING "Flags appended for the sources under tests/, e.g. -O1")
# Unity build of each test executable (CMake UNITY_BUILD, batches of 8 files): the files of one executable share the
# parse of gtest, Eigen and the firmware headers and their common instantiations, which halves the CPU time of
# compiling the suite. On in the CI presets; the default (off) compiles every test file on its own.
option(WBL_TEST_UNITY "Compile each test executable as a unity build" OFF)
# Off: tests, benchmarks and oracles whose libraries are missing are left out with a message (cmake/WblOptionalDeps).
option(WBL_REQUIRE_TEST_DEPS "Fail the configuration when a test or benchmark dependency is missing" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(WblOptionalDeps)

# ---- Build flags, on targets only ------------------------------------------------------------------------------------
# -ffp-contract=off: no FMA contraction anywhere, so simulation runs are bit-identical across build types and the
# header-inlined Box2D math matches the library's (Box2D 2.4 manual).
add_library(wbl_build_options INTERFACE)
add_library(wbl::build_options ALIAS wbl_build_options)
target_compile_options(wbl_build_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow -ffp-contract=off
                       $<$<BOOL:${WBL_STRICT}>:-Werror>)
if(WBL_SANITIZE)
  target_compile_options(wbl_build_options INTERFACE -fsanitize=${WBL_SANITIZE} -fno-omit-frame-pointer
                         -fno-sanitize-recover=all)
  target_link_options(wbl_build_options INTERFACE -fsanitize=${WBL_SANITIZE})
endif()

# Eigen 3.4, with the project eigen_assert hook force-included into every translation unit (eigen_hook.hpp).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
add_library(wbl_eigen INTERFACE)
add_library(wbl::eigen ALIAS wbl_eigen)
target_link_libraries(wbl_eigen INTERFACE Eigen3::Eigen)
target_compile_options(wbl_eigen INTERFACE
  "SHELL:-include $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/firmware/include/wbl/eigen_hook.hpp>$<INSTALL_INTERFACE:wbl/eigen_hook.hpp>")

add_subdirectory(firmware)
if(NOT WBL_FIRMWARE_ONLY)
  add_subdirectory(hal)
  # sim/ always: its file I/O library (sim/io) serves the host tools too; the simulator itself only with
  # WBL_BUILD_SIM (sim/CMakeLists.txt).
  add_subdirectory(sim)
  # Host programs; those that need the simulator skip themselves when wbl::sim is absent (aarch64 cross build).
  add_subdirectory(host)
  add_subdirectory(tools)
  if(WBL_BUILD_TESTS)
    enable_testing()
    if(WBL_GTEST_SOURCE_DIR)
      # Cross builds (cmake/toolchains/*): GoogleTest compiled for the target from Debian's source package, found
      # by tests/CMakeLists.txt's find_package(GTest) through a stand-in package config.
      set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
      add_subdirectory(${WBL_GTEST_SOURCE_DIR} ${PROJECT_BINARY_DIR}/_deps/googletest EXCLUDE_FROM_ALL SYSTEM)
      set(GTest_DIR ${PROJECT_SOURCE_DIR}/cmake/gtest_in_tree CACHE PATH "" FORCE)
    endif()
    add_subdirectory(tests)
  endif()
endif()

# ---- Install: headers, firmware archives, CMake package (cmake/WblInstall.cmake) ---------------------------------
if(PROJECT_IS_TOP_LEVEL)
  include(WblInstall)
endif()

# ---- Lint: check-format, format, check-tidy over firmware/ and hal/ (cmake/WblLint.cmake) ------------------------
if(PROJECT_IS_TOP_LEVEL)
  include(WblLint)
endif()

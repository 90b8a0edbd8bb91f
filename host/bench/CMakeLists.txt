# Shared HQP problem sets (include/wbl/bench/): the seeded problem generator and the ALGLIB QP-BLEIC two-level
# wrapper (the paper's solver, header-only), used by wbl_bench_hqp below and by tests/hqp. Defined before the
# benchmark switch below, since the tests need them in builds without benchmarks. The generator's Eigen-heavy parts
# (the Jacobian, the eigenvalue test) are compiled once here instead of in each of the four units that use it.
if(TARGET wbl_fw_hqp)
  add_library(wbl_hqp_problems STATIC src/hqp_problem_gen.cpp)
  add_library(wbl::hqp_problems ALIAS wbl_hqp_problems)
  target_include_directories(wbl_hqp_problems PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(wbl_hqp_problems PUBLIC wbl::fw_hqp PRIVATE wbl::build_options)
  # ALGLIB (GPL, Debian libalglib-dev): benchmark and test code only, never linked into `wbl` or the firmware. The
  # cross presets (no arm64 ALGLIB) set WBL_TEST_ORACLES=OFF.
  if(WBL_TEST_ORACLES)
    find_library(WBL_ALGLIB_LIBRARY alglib)
    find_path(WBL_ALGLIB_INCLUDE libalglib/optimization.h)
    if(WBL_ALGLIB_LIBRARY AND WBL_ALGLIB_INCLUDE)
      add_library(wbl_alglib INTERFACE)
      add_library(wbl::alglib ALIAS wbl_alglib)
      target_link_libraries(wbl_alglib INTERFACE ${WBL_ALGLIB_LIBRARY})
      target_include_directories(wbl_alglib SYSTEM INTERFACE ${WBL_ALGLIB_INCLUDE})
    else()
      wbl_missing_dependency("HQP vs ALGLIB (hqp_alglib_test, wbl_bench_hqp's ALGLIB rows, `wbl bench` comparison)"
                             "ALGLIB (libalglib-dev)")
    endif()
  endif()
endif()

# Benchmarks (Google Benchmark). One executable per <name>_bench.cpp: wbl_bench_<name>, linked with the whole
# firmware. A file <name>_bench.cmake beside it may add libraries: target_link_libraries(wbl_bench_<name> ...).
if(NOT WBL_BUILD_BENCHMARKS)
  return()
endif()
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  wbl_missing_dependency("benchmarks (host/bench)" "Google Benchmark (libbenchmark-dev)")
  return()
endif()
file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(_b IN LISTS _benches)
  get_filename_component(_n ${_b} NAME_WE)
  string(REGEX REPLACE "_bench$" "" _n ${_n})
  add_executable(wbl_bench_${_n} ${_b})
  target_link_libraries(wbl_bench_${_n} PRIVATE wbl::firmware wbl::hal benchmark::benchmark wbl::build_options)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_n}_bench.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${_n}_bench.cmake)
  endif()
endforeach()

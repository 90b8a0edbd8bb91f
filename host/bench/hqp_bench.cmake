# ALGLIB (GPL, Debian libalglib-dev) is the comparison solver: benchmark/test code only, and optional (a run-only
# install has no libalglib-dev; the cross presets set WBL_TEST_ORACLES=OFF). The problem generator and the ALGLIB
# two-level wrapper are shared with tests/hqp.
target_include_directories(wbl_bench_hqp PRIVATE ${PROJECT_SOURCE_DIR}/tests/hqp)
find_library(WBL_ALGLIB_LIBRARY alglib)
find_path(WBL_ALGLIB_INCLUDE libalglib/optimization.h)
if(WBL_TEST_ORACLES AND WBL_ALGLIB_LIBRARY AND WBL_ALGLIB_INCLUDE)
  target_link_libraries(wbl_bench_hqp PRIVATE ${WBL_ALGLIB_LIBRARY})
  target_compile_definitions(wbl_bench_hqp PRIVATE WBL_HQP_BENCH_ALGLIB=1)
endif()
# The warm set is the sequence of HQP problems the controller builds along a shipped scenario (simulator runner);
# without the simulator the bench falls back to a synthetic closed-loop trajectory.
if(TARGET wbl_sim_run)
  target_link_libraries(wbl_bench_hqp PRIVATE wbl::sim_run)
  target_compile_definitions(wbl_bench_hqp PRIVATE WBL_HQP_BENCH_SCENARIO=1
                             WBL_DEFAULT_SCENARIO="${PROJECT_SOURCE_DIR}/host/data/scenarios/reactive_pick_and_place.scn")
endif()

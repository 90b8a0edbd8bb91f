# The problem generator and the ALGLIB two-level wrapper (wbl::hqp_problems, wbl::alglib: host/bench/CMakeLists.txt).
# Without ALGLIB the program times the project's solver and the nullspace_qr yardstick only; `wbl bench` then says
# that the comparison is not built.
target_link_libraries(wbl_bench_hqp PRIVATE wbl::hqp_problems)
if(TARGET wbl_alglib)
  target_link_libraries(wbl_bench_hqp PRIVATE wbl::alglib)
  target_compile_definitions(wbl_bench_hqp PRIVATE WBL_HQP_BENCH_ALGLIB=1)
endif()
# The warm set is the sequence of HQP problems the controller builds along a shipped scenario (simulator runner);
# without the simulator the bench falls back to a synthetic closed-loop trajectory.
if(TARGET wbl_sim_run)
  target_link_libraries(wbl_bench_hqp PRIVATE wbl::sim_run)
  target_compile_definitions(wbl_bench_hqp PRIVATE WBL_HQP_BENCH_SCENARIO=1
                             WBL_DEFAULT_SCENARIO="${PROJECT_SOURCE_DIR}/host/data/scenarios/reactive_pick_and_place.scn")
endif()

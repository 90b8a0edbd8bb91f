# HQP solver tests. hqp_solver_test: hand-derived problems + KKT oracle on random problems (unit). hqp_rows_test:
# the same for the inequality rows above level 0.
# hqp_alglib_test: >= 100k seeded problems against ALGLIB QP-BLEIC, the paper's solver (slow; GPL ALGLIB, test only).
# The problem generator and the ALGLIB wrapper are shared with the benchmark (wbl::hqp_problems, wbl::alglib in
# host/bench); the KKT certificate (hqp_kkt.hpp) is test-only.
# The KKT oracle is compiled once for the three units that grade with it (its dynamic-size decompositions cost
# about 15 s of compile per unit).
add_library(wbl_hqp_kkt STATIC hqp_kkt.cpp)
target_include_directories(wbl_hqp_kkt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wbl_hqp_kkt PUBLIC wbl::eigen PRIVATE wbl::build_options)
wbl_test_sources_flags(wbl_hqp_kkt)
# The small solver sizes of the hand-derived problems, instantiated once for both units (small_solvers.hpp).
add_library(wbl_hqp_small_solvers STATIC small_solvers.cpp)
target_include_directories(wbl_hqp_small_solvers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wbl_hqp_small_solvers PUBLIC wbl::fw_hqp PRIVATE wbl::build_options)
wbl_test_sources_flags(wbl_hqp_small_solvers)
wbl_add_gtest(hqp_solver_test SOURCES hqp_solver_test.cpp
              LIBS wbl::fw_hqp wbl::hqp_problems wbl_hqp_kkt wbl_hqp_small_solvers)
wbl_add_gtest(hqp_rows_test SOURCES hqp_rows_test.cpp
              LIBS wbl::fw_hqp wbl::hqp_problems wbl_hqp_kkt wbl_hqp_small_solvers)

if(TARGET wbl_alglib)  # WBL_TEST_ORACLES=OFF (cross builds) or no libalglib-dev: host/bench says which
  wbl_add_gtest(hqp_alglib_test SOURCES hqp_alglib_test.cpp LIBS wbl::fw_hqp wbl::hqp_problems wbl::alglib wbl_hqp_kkt
                LABELS slow TIMEOUT 400)
endif()

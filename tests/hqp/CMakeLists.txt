# HQP solver tests. hqp_solver_test: hand-derived problems + KKT oracle on random problems (unit). hqp_rows_test:
# the same for the inequality rows above level 0.
# hqp_alglib_test: >= 100k seeded problems against ALGLIB QP-BLEIC, the paper's solver (slow; GPL ALGLIB, test only).
# The problem generator and the ALGLIB wrapper are shared with the benchmark (wbl::hqp_problems, wbl::alglib in
# host/bench); the KKT certificate (hqp_kkt.hpp) is test-only.
wbl_add_gtest(hqp_solver_test SOURCES hqp_solver_test.cpp LIBS wbl::fw_hqp wbl::hqp_problems)
target_include_directories(hqp_solver_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
wbl_add_gtest(hqp_rows_test SOURCES hqp_rows_test.cpp LIBS wbl::fw_hqp wbl::hqp_problems)
target_include_directories(hqp_rows_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

if(TARGET wbl_alglib)  # WBL_TEST_ORACLES=OFF (cross builds) or no libalglib-dev: host/bench says which
  wbl_add_gtest(hqp_alglib_test SOURCES hqp_alglib_test.cpp LIBS wbl::fw_hqp wbl::hqp_problems wbl::alglib LABELS slow
                TIMEOUT 400)
  if(TARGET hqp_alglib_test)  # not built with WBL_SLOW_TESTS=OFF
    target_include_directories(hqp_alglib_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  endif()
endif()

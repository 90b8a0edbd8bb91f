# Simulator tests. Unit tests of the plant alone (simple commands) always build; the closed-loop acceptance tests
# need wbl::sim_run (KMP + controller + model).
if(NOT TARGET wbl_sim)  # WBL_BUILD_SIM=OFF (aarch64 cross build: no arm64 Box2D)
  return()
endif()
wbl_add_gtest(wbl_sim_unit_tests
  SOURCES base_shaper_test.cpp simulator_test.cpp scenario_parser_test.cpp svg_plot_test.cpp
  LIBS wbl::sim wbl::plot)
target_compile_definitions(wbl_sim_unit_tests PRIVATE WBL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(TARGET wbl_sim_run)
  wbl_add_gtest(wbl_report_checks_test SOURCES report_checks_test.cpp tick_log_test.cpp init_text_test.cpp
                LIBS wbl::sim_run)
endif()
if(TARGET wbl_sim_run AND TARGET wbl_learning)
  wbl_add_gtest(wbl_sim_model_load_test SOURCES model_load_test.cpp LIBS wbl::sim_run wbl::learning)
  target_compile_definitions(wbl_sim_model_load_test PRIVATE WBL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

if(TARGET wbl_sim_run AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/acceptance_test.cpp)
  wbl_add_gtest(wbl_sim_acceptance_tests SOURCES acceptance_test.cpp LIBS wbl::sim_run LABELS slow TIMEOUT 600)
  if(TARGET wbl_sim_acceptance_tests)  # not built with WBL_SLOW_TESTS=OFF
    target_compile_definitions(wbl_sim_acceptance_tests PRIVATE WBL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endif()

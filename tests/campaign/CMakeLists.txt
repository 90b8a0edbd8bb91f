# The scenario campaign (host/campaign): the generator (determinism, what each family covers, the expectations),
# the tally's acceptance, and a small end-to-end campaign through the `wbl` program (label slow).
if(NOT TARGET wbl_campaign)
  return()
endif()
wbl_add_gtest(campaign_generator_test SOURCES generator_test.cpp family_coverage_test.cpp tally_test.cpp
  LIBS wbl::campaign)
if(TARGET wbl)
  wbl_add_gtest(campaign_end_to_end_test SOURCES end_to_end_test.cpp json_check.cpp LIBS wbl::campaign LABELS slow
    TIMEOUT 300)
  if(TARGET campaign_end_to_end_test)  # not built with WBL_SLOW_TESTS=OFF
    add_dependencies(campaign_end_to_end_test wbl)
    target_compile_definitions(campaign_end_to_end_test PRIVATE WBL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                               WBL_CLI_PROGRAM="$<TARGET_FILE:wbl>")
  endif()
endif()

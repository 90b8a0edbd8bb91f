# wbl_missing_dependency(<what is left out> <what is missing>): the main job (`wbl` and the simulation) needs only
# CMake, a C++20 compiler, Eigen and Box2D. Tests, benchmarks and oracles need more (GoogleTest, Google Benchmark,
# Orocos KDL, ALGLIB, Node.js, Chromium); when one is missing, the part that needs it is left out with a message, so
# a machine with only the "run" packages (tools/ci/install_deps.sh run) configures and builds `wbl`. With
# WBL_REQUIRE_TEST_DEPS=ON (presets ci and sanitize) a missing dependency fails the configuration instead: a CI run
# never passes by silently building fewer tests.
function(wbl_missing_dependency what missing)
  if(WBL_REQUIRE_TEST_DEPS)
    message(FATAL_ERROR "${what}: ${missing} not found (tools/ci/install_deps.sh test installs it)")
  endif()
  message(STATUS "${what}: not built, ${missing} not found (tools/ci/install_deps.sh test installs it)")
endfunction()

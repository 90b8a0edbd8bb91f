# The `wbl` command-line program: a dispatch table (commands.cpp) over cmd_*.cpp subcommands.
if(NOT TARGET wbl_sim_run)
  message(STATUS "wbl (host/cli) not built yet: wbl::sim_run is missing")
  return()
endif()
file(GLOB _wbl_cli_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(wbl ${_wbl_cli_src})
target_link_libraries(wbl PRIVATE wbl::sim_run wbl::sim wbl::build_options)
target_compile_definitions(wbl PRIVATE WBL_SOURCE_DIR="${PROJECT_SOURCE_DIR}" WBL_VERSION="${PROJECT_VERSION}")
# Subcommands that need more libraries add them in a <name>.cmake file here.
file(GLOB _wbl_cli_cmake CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(_f IN LISTS _wbl_cli_cmake)
  include(${_f})
endforeach()

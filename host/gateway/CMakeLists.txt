# Gateway emulator: the simulator behind the gateway CAN protocol. Library + standalone `wbl_gateway`;
# the `wbl gateway` subcommand (host/cli/cmd_gateway.cpp) calls the same gateway_main().
if(NOT TARGET wbl_hal_socketcan OR NOT TARGET wbl_sim)
  return()
endif()
add_library(wbl_gateway_emu STATIC src/emulator.cpp src/gateway_main.cpp src/can_hal.cpp src/link_text.cpp)
add_library(wbl::gateway_emu ALIAS wbl_gateway_emu)
target_include_directories(wbl_gateway_emu PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wbl_gateway_emu PUBLIC wbl::sim wbl::hal_socketcan wbl::rt PRIVATE wbl::build_options)
target_compile_definitions(wbl_gateway_emu PRIVATE WBL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(wbl_gateway src/main.cpp)
target_link_libraries(wbl_gateway PRIVATE wbl::gateway_emu wbl::build_options)

# `wbl gateway` and `wbl run --hal socketcan`: the gateway emulator and the controller's SocketCAN HAL.
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  target_link_libraries(wbl PRIVATE wbl::gateway_emu wbl::robot)
  target_compile_definitions(wbl PRIVATE WBL_HAVE_SOCKETCAN=1)
endif()

# HAL: the interfaces the core runs behind (header-only; their POD messages are the firmware's own,
# firmware/include/wbl/hal/messages.hpp), plus the SocketCAN backend (hal/socketcan, Linux only).
add_library(wbl_hal INTERFACE)
add_library(wbl::hal ALIAS wbl_hal)
target_include_directories(wbl_hal INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                             $<INSTALL_INTERFACE:include>)
target_link_libraries(wbl_hal INTERFACE wbl::fw_core)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/socketcan/CMakeLists.txt)
  add_subdirectory(socketcan)
endif()

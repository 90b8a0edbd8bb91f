# Host programs and their libraries, in dependency order: the loop runner (rt), the gateway emulator and CAN HAL
# (gateway), the robot runner (robot), the scenario campaign (campaign), then the programs that use them (bench,
# cli).
foreach(_d IN ITEMS rt gateway robot bench campaign cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_d}/CMakeLists.txt)
    add_subdirectory(${_d})
  endif()
endforeach()

# The firmware core: no heap, no exceptions, no RTTI, fixed-size Eigen only.
# Each component is one folder: headers in include/wbl/<component>/, sources in src/<component>/ with a
# CMakeLists.txt that calls wbl_firmware_component(). Every component is its own static library (so a broken
# component does not stop the others from building); wbl::firmware links them all.

# wbl_firmware_component(<name> [DEPS <other components...>])
# Creates wbl_fw_<name> (alias wbl::fw_<name>) from src/<name>/*.cpp with the freestanding flags, and checks after
# every build that none of its objects references the heap, exceptions or RTTI.
function(wbl_firmware_component name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  add_library(wbl_fw_${name} STATIC ${_src})
  add_library(wbl::fw_${name} ALIAS wbl_fw_${name})
  target_include_directories(wbl_fw_${name} PUBLIC
    $<BUILD_INTERFACE:${WBL_FIRMWARE_INCLUDE_DIR}> $<INSTALL_INTERFACE:include>)
  target_link_libraries(wbl_fw_${name} PUBLIC wbl::eigen PRIVATE wbl::build_options)
  foreach(_d IN LISTS ARG_DEPS)
    target_link_libraries(wbl_fw_${name} PUBLIC wbl_fw_${_d})
  endforeach()
  # -fno-threadsafe-statics: no __cxa_guard_* references from function-local statics.
  target_compile_options(wbl_fw_${name} PRIVATE -fno-exceptions -fno-rtti -fno-threadsafe-statics)
  target_compile_definitions(wbl_fw_${name} PRIVATE WBL_FIRMWARE_BUILD=1)
  if(CMAKE_NM)
    add_custom_command(TARGET wbl_fw_${name} POST_BUILD
      COMMAND ${PROJECT_SOURCE_DIR}/tools/ci/check_firmware_symbols.sh ${CMAKE_NM} $<TARGET_FILE:wbl_fw_${name}>
      COMMENT "Checking wbl_fw_${name} for heap/exception symbols" VERBATIM)
  endif()
  set_property(GLOBAL APPEND PROPERTY WBL_FIRMWARE_COMPONENTS wbl_fw_${name})
endfunction()

set(WBL_FIRMWARE_INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include)

# core first (everything depends on it), then the other components in alphabetical order.
add_subdirectory(src/core)
file(GLOB _wbl_components LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/src/*)
list(SORT _wbl_components)
foreach(_c IN LISTS _wbl_components)
  if(NOT _c STREQUAL "core" AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${_c}/CMakeLists.txt)
    add_subdirectory(src/${_c})
  endif()
endforeach()

add_library(wbl_firmware INTERFACE)
add_library(wbl::firmware ALIAS wbl_firmware)
get_property(_all GLOBAL PROPERTY WBL_FIRMWARE_COMPONENTS)
target_link_libraries(wbl_firmware INTERFACE ${_all})

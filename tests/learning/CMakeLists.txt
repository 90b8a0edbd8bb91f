# Offline learning (tools/learning, tools/demos) and the firmware model-file parser (firmware/src/model).
wbl_add_gtest(learning_test
  SOURCES gmm_gmr_test.cpp demo_test.cpp model_file_test.cpp mkmp_ood_test.cpp shipped_model_parse_test.cpp tkmp_model_test.cpp
          file_io_test.cpp demo_input_test.cpp
  LIBS wbl::learning wbl::fw_kmp wbl::io)
target_include_directories(learning_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# The command-line tests start wbl_learn themselves: through the emulator in cross builds (qemu-aarch64).
set(_wbl_learn_cmd "$<TARGET_FILE:wbl_learn>")
if(CMAKE_CROSSCOMPILING_EMULATOR)
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " _wbl_emulator)
  set(_wbl_learn_cmd "${_wbl_emulator} $<TARGET_FILE:wbl_learn>")
endif()
target_compile_definitions(learning_test PRIVATE WBL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           WBL_LEARN_EXE="${_wbl_learn_cmd}")
add_dependencies(learning_test wbl_learn)  # the command-line tests run it

# Re-learns the shipped model from the shipped demos (~5 s native; far slower under qemu/sanitizers): label slow.
wbl_add_gtest(learning_regen_test SOURCES shipped_model_regen_test.cpp LIBS wbl::learning LABELS slow TIMEOUT 600)
if(TARGET learning_regen_test)  # not built with WBL_SLOW_TESTS=OFF
  target_include_directories(learning_regen_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(learning_regen_test PRIVATE WBL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

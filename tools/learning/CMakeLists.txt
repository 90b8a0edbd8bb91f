# Offline learning (host code): human -> robot mapping, GMM/GMR, T-KMP/M-KMP references, model file writer.
add_library(wbl_learning STATIC src/learn.cpp src/mapping.cpp src/model_writer.cpp)
add_library(wbl::learning ALIAS wbl_learning)
target_include_directories(wbl_learning PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wbl_learning PUBLIC wbl::demos wbl::fw_model PRIVATE wbl::io wbl::build_options)

add_executable(wbl_learn src/learn_main.cpp)
target_link_libraries(wbl_learn PRIVATE wbl::learning wbl::io wbl::build_options)

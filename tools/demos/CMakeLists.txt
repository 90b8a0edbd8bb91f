# Demonstration data: the CSV format (reader/writer), the scene geometry, and the synthetic demo generator.
add_library(wbl_demos STATIC src/demo_csv.cpp src/generator.cpp src/scene.cpp)
add_library(wbl::demos ALIAS wbl_demos)
target_include_directories(wbl_demos PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wbl_demos PUBLIC wbl::fw_core PRIVATE wbl::io wbl::build_options)

add_executable(wbl_make_demos src/make_demos_main.cpp)
target_link_libraries(wbl_make_demos PRIVATE wbl::demos wbl::build_options)

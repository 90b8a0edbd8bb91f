# wbl::io — bounded, never-throwing, never-blocking whole-file reads and checked writes for the scenario runner and
# the host tools (model files, demonstration CSVs, scenarios): regular files only, a size cap, an error code on every
# call.
add_library(wbl_io STATIC src/file_io.cpp)
add_library(wbl::io ALIAS wbl_io)
target_include_directories(wbl_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wbl_io PRIVATE wbl::build_options)

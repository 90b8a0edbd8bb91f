# wbl::plot — dependency-free SVG plotting for the simulator's run reports.
add_library(wbl_plot STATIC src/svg_plot.cpp)
add_library(wbl::plot ALIAS wbl_plot)
target_include_directories(wbl_plot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wbl_plot PRIVATE wbl::build_options)

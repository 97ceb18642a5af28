# ppfc_plot: the programs' plots (gnuplot). Internal to apps/: not installed, so the
# libraries never launch programs.
add_library(ppfc_plot STATIC src/gnuplot.cpp src/run_plots.cpp)
target_include_directories(ppfc_plot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ppfc_plot PUBLIC ppfc::sim PRIVATE ppfc_warnings)
# Linked into the Python module (python/) too, a shared object.
set_target_properties(ppfc_plot PROPERTIES POSITION_INDEPENDENT_CODE ON)

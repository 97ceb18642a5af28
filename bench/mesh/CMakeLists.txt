# Scanned surfaces (issue 19): a 1M-triangle mesh loaded and planned, one ray cast, one
# closest point (Embree), and the nanoflann closest-vertex query the choice was weighed
# against.
ppfc_add_bench(bench_mesh SOURCES bench_mesh.cpp LIBS ppfc::sim ppfc_dep::nanoflann)
# nanoflann's buildIndex trips GCC 12's -Wnull-dereference (see sim/CMakeLists.txt).
set_source_files_properties(bench_mesh.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)

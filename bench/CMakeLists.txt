find_package(benchmark REQUIRED)
file(GLOB TPSMOOTH_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
add_executable(tpsmooth_bench ${TPSMOOTH_BENCH_SOURCES})
target_link_libraries(tpsmooth_bench PRIVATE tpsmooth benchmark::benchmark benchmark::benchmark_main)
tpsmooth_warnings(tpsmooth_bench)
# Built by `make bench`, never by `make test`.
set_target_properties(tpsmooth_bench PROPERTIES EXCLUDE_FROM_ALL TRUE)
# Writes the generated 10^6-line program of the scale benchmark to a file.
add_executable(tpsmooth_make_raster make_raster.cpp)
target_link_libraries(tpsmooth_make_raster PRIVATE fmt::fmt)
tpsmooth_warnings(tpsmooth_make_raster)
set_target_properties(tpsmooth_make_raster PROPERTIES EXCLUDE_FROM_ALL TRUE)
# OpenCASCADE's point fitting against the optimal method (make occt-compare);
# only where OpenCASCADE is installed, never part of the tests.
find_package(OpenCASCADE QUIET COMPONENTS FoundationClasses ModelingData ModelingAlgorithms)
if(OpenCASCADE_FOUND)
  add_executable(tpsmooth_occt_compare occt_compare.cpp)
  target_include_directories(tpsmooth_occt_compare SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
  target_link_libraries(tpsmooth_occt_compare PRIVATE tpsmooth TKGeomAlgo TKGeomBase TKG3d TKMath TKernel)
  tpsmooth_warnings(tpsmooth_occt_compare)
  set_target_properties(tpsmooth_occt_compare PROPERTIES EXCLUDE_FROM_ALL TRUE)
endif()

# libFuzzer targets (configured with -DTPSMOOTH_FUZZ=ON and clang, see
# cmake/fuzz.cmake); run by `make fuzz` and, briefly, by `make test`.
foreach(target gcode dxf json csv smooth)
  tpsmooth_fuzz_target(${target}_fuzz ${CMAKE_CURRENT_SOURCE_DIR}/${target}_fuzz.cpp)
endforeach()

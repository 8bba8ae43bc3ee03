# libFuzzer targets (configured with -DTPSMOOTH_FUZZ=ON and clang, see
# cmake/fuzz.cmake); run by `make fuzz` and, briefly, by `make test`.
foreach(target gcode dxf json csv smooth)
  tpsmooth_fuzz_target(${target}_fuzz ${CMAKE_CURRENT_SOURCE_DIR}/${target}_fuzz.cpp)
endforeach()
# LinuxCNC's rs274 as the oracle of the reader, on generated programs (tests/support).
tpsmooth_fuzz_target(rs274_diff_fuzz ${CMAKE_CURRENT_SOURCE_DIR}/rs274_diff_fuzz.cpp)
target_include_directories(rs274_diff_fuzz PRIVATE ${CMAKE_SOURCE_DIR}/tests ${CMAKE_SOURCE_DIR}/src)
target_compile_definitions(rs274_diff_fuzz PRIVATE TPSMOOTH_SOURCE_DIR="${CMAKE_SOURCE_DIR}" TPSMOOTH_CLI="tpsmooth")

# libFuzzer build (TPSMOOTH_FUZZ): clang only. Everything is instrumented for
# coverage, AddressSanitizer and UndefinedBehaviorSanitizer; the fuzz targets
# in tests/fuzz link the libFuzzer driver. Any UBSan report aborts, so the
# fuzzer records it as a crash.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TPSMOOTH_FUZZ needs clang (for example -DCMAKE_CXX_COMPILER=clang++-14), "
                      "got ${CMAKE_CXX_COMPILER_ID}")
endif()
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                    -fno-omit-frame-pointer -g)
add_link_options(-fsanitize=address,undefined)

# A fuzz target: one source under tests/fuzz, linked with the libFuzzer main.
function(tpsmooth_fuzz_target name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE tpsmooth)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  tpsmooth_warnings(${name})
endfunction()

cmake_minimum_required(VERSION 3.25)
project(tpsmooth VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(TPSMOOTH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TPSMOOTH_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(TPSMOOTH_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(TPSMOOTH_SANITIZE)
  # Any report is a failure: UBSan does not recover, ASan aborts. GCC's
  # "undefined" leaves out float-cast-overflow (a double out of an integer's
  # range cast to it, e.g. a sample count from a huge length / step), which
  # clang's includes: asked for by name.
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()

# The Python module needs the library position-independent; a sanitized
# module would not load into an uninstrumented Python.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)  # Debian's, whatever else is on PATH
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python3 QUIET COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(Python3_FOUND AND pybind11_FOUND AND NOT TPSMOOTH_SANITIZE AND NOT TPSMOOTH_FUZZ)
  set(TPSMOOTH_PYTHON_DEFAULT ON)
else()
  set(TPSMOOTH_PYTHON_DEFAULT OFF)
endif()
option(TPSMOOTH_PYTHON "Build the Python module (python/)" ${TPSMOOTH_PYTHON_DEFAULT})
if(TPSMOOTH_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

option(TPSMOOTH_FUZZ "Build everything with clang's libFuzzer instrumentation, ASan and UBSan, and the fuzz targets" OFF)
if(TPSMOOTH_FUZZ)
  include(cmake/fuzz.cmake)
endif()

include(cmake/warnings.cmake)

# Every dependency is a Debian package found on the system; nothing is fetched.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(DXFLIB REQUIRED IMPORTED_TARGET dxflib)

file(GLOB_RECURSE TPSMOOTH_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.cpp)
add_library(tpsmooth STATIC ${TPSMOOTH_SOURCES})
add_library(tpsmooth::tpsmooth ALIAS tpsmooth)
target_include_directories(tpsmooth PUBLIC
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# Internals (src/**.hpp): the library's own, and the tests' through their private path.
target_include_directories(tpsmooth PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(tpsmooth
  PUBLIC Eigen3::Eigen fmt::fmt
  PRIVATE nlohmann_json::nlohmann_json PkgConfig::DXFLIB)
tpsmooth_warnings(tpsmooth)

file(GLOB TPSMOOTH_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/apps/cli/*.cpp)
add_executable(tpsmooth_cli ${TPSMOOTH_CLI_SOURCES})
set_target_properties(tpsmooth_cli PROPERTIES OUTPUT_NAME tpsmooth)
target_link_libraries(tpsmooth_cli PRIVATE tpsmooth CLI11::CLI11 nlohmann_json::nlohmann_json)
tpsmooth_warnings(tpsmooth_cli)

# cmake --install BUILD --prefix P: headers, the static library, the command
# and a CMake package (find_package(tpsmooth) gives tpsmooth::tpsmooth).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS tpsmooth EXPORT tpsmoothTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS tpsmooth_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/tpsmooth DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(TPSMOOTH_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/tpsmooth)
install(EXPORT tpsmoothTargets NAMESPACE tpsmooth:: DESTINATION ${TPSMOOTH_CMAKE_DIR})
configure_package_config_file(cmake/tpsmoothConfig.cmake.in ${CMAKE_BINARY_DIR}/tpsmoothConfig.cmake
                              INSTALL_DESTINATION ${TPSMOOTH_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/tpsmoothConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/tpsmoothConfig.cmake ${CMAKE_BINARY_DIR}/tpsmoothConfigVersion.cmake
        DESTINATION ${TPSMOOTH_CMAKE_DIR})

if(TPSMOOTH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(TPSMOOTH_PYTHON)
  add_subdirectory(python)
endif()
if(TPSMOOTH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TPSMOOTH_BUILD_BENCH AND NOT TPSMOOTH_FUZZ)
  add_subdirectory(bench)
endif()

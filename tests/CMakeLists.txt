find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB_RECURSE TPSMOOTH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(tpsmooth_tests ${TPSMOOTH_TEST_SOURCES})
target_link_libraries(tpsmooth_tests PRIVATE tpsmooth GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
target_include_directories(tpsmooth_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/src)
# Tests of the command line run the real binary on files in tests/data.
target_compile_definitions(tpsmooth_tests PRIVATE
  TPSMOOTH_CLI="$<TARGET_FILE:tpsmooth_cli>"
  TPSMOOTH_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  TPSMOOTH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(tpsmooth_tests tpsmooth_cli)
tpsmooth_warnings(tpsmooth_tests)
# The corpus's largest programs take minutes under the sanitizers.
gtest_discover_tests(tpsmooth_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-LinuxcncSimulator.*" PROPERTIES TIMEOUT 1500)
# LinuxCNC's simulator runs one instance per machine at a time.
gtest_discover_tests(tpsmooth_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "LinuxcncSimulator.*"
                     PROPERTIES TIMEOUT 1500 RESOURCE_LOCK linuxcnc_simulator)
# The installed CMake package, used by a project outside the tree.
if(TPSMOOTH_SANITIZE)
  set(TPSMOOTH_CONSUMER_FLAGS "-fsanitize=address,undefined,float-cast-overflow")
elseif(TPSMOOTH_FUZZ)
  set(TPSMOOTH_CONSUMER_FLAGS "-fsanitize=address,undefined")
endif()
add_test(NAME Package.ConsumerBuildsAgainstTheInstalledPackage
         COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR} -DSOURCE=${CMAKE_SOURCE_DIR}
                 -DWORK=${CMAKE_BINARY_DIR}/package-test "-DFLAGS=${TPSMOOTH_CONSUMER_FLAGS}"
                 -DCOMPILER=${CMAKE_CXX_COMPILER}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/package/install_and_consume.cmake)
set_tests_properties(Package.ConsumerBuildsAgainstTheInstalledPackage PROPERTIES TIMEOUT 600)
# The Python module against the command line (pytest, Debian's python3).
if(TPSMOOTH_PYTHON)
  add_test(NAME Python.ModuleGivesTheCommandsNumbers
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(Python.ModuleGivesTheCommandsNumbers PROPERTIES TIMEOUT 900 ENVIRONMENT
    "PYTHONPATH=${TPSMOOTH_PYTHON_OUTPUT}/..;TPSMOOTH_CLI=$<TARGET_FILE:tpsmooth_cli>;TPSMOOTH_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
  # pip install --no-build-isolation into a venv, from a copy of the tree (a full build).
  add_test(NAME Python.PipInstallsTheModuleIntoAVenv
           COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_SOURCE_DIR} -DWORK=${CMAKE_BINARY_DIR}/pip-test
                   -DPYTHON=${Python3_EXECUTABLE} -P ${CMAKE_CURRENT_SOURCE_DIR}/python/pip_install.cmake)
  set_tests_properties(Python.PipInstallsTheModuleIntoAVenv PROPERTIES TIMEOUT 1800)
endif()

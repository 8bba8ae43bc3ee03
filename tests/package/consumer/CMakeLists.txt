# A project outside the tree that uses the installed package.
cmake_minimum_required(VERSION 3.25)
project(tpsmooth_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(tpsmooth 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE tpsmooth::tpsmooth)

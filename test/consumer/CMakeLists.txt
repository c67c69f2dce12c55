# An outside project that uses an installed mlsurf.
cmake_minimum_required(VERSION 3.16)
project(mlsurf_consumer LANGUAGES CXX)
find_package(mlsurf REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE mlsurf::mlsurf)

# An outside project that uses an installed mlsurf, with plain flags.
cmake_minimum_required(VERSION 3.16)
project(mlsurf_consumer LANGUAGES CXX)
find_package(mlsurf REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE mlsurf::mlsurf)

# CGAL's own jet normals beside mlsurf's, in one program.
find_package(CGAL REQUIRED)
include(CGAL_Eigen3_support)
add_executable(mixed_jet mixed_jet.cpp)
target_link_libraries(mixed_jet PRIVATE mlsurf::mlsurf CGAL::CGAL CGAL::Eigen3_support)

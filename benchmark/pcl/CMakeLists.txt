# PCL's MovingLeastSquares for benchmark/smoothing.sh, as a project of its
# own so that PCL (Debian's libpcl-dev, for comparisons only) never enters
# mlsurf's build.
cmake_minimum_required(VERSION 3.16)
project(mlsurf_pcl_peer C CXX)
# Debian's VTK, which PCL pulls in, names MPI::MPI_C in its targets.
find_package(MPI COMPONENTS C)
find_package(PCL 1.10 REQUIRED COMPONENTS common kdtree search surface)
add_executable(pcl_mls pcl_mls.cpp)
target_include_directories(pcl_mls PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(pcl_mls PRIVATE ${PCL_LIBRARIES})
target_compile_features(pcl_mls PRIVATE cxx_std_17)

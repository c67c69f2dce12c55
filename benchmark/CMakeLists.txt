find_package(benchmark REQUIRED)
add_executable(bench_mlsurf bench_mlsurf.cpp)
target_link_libraries(bench_mlsurf PRIVATE mlsurf Eigen3::Eigen OpenMP::OpenMP_CXX benchmark::benchmark)
target_compile_definitions(bench_mlsurf PRIVATE MLSURF_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")

# CGAL's point-set smoothing as a pre-pass (doc/scans.md measures it).
add_executable(cgal_smooth cgal_smooth.cpp)
target_link_libraries(cgal_smooth PRIVATE CGAL::CGAL Eigen3::Eigen)
target_compile_definitions(cgal_smooth PRIVATE CGAL_EIGEN3_ENABLED)

# The fit's largest parts, their resident memory (doc/performance.md).
add_executable(memory_parts memory_parts.cpp)
target_link_libraries(memory_parts PRIVATE mlsurf)

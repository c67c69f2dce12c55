find_package(benchmark REQUIRED)
add_executable(bench_mlsurf bench_mlsurf.cpp)
target_link_libraries(bench_mlsurf PRIVATE mlsurf Eigen3::Eigen OpenMP::OpenMP_CXX benchmark::benchmark)
target_compile_definitions(bench_mlsurf PRIVATE MLSURF_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")

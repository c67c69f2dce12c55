# src/core reads as the pipeline: points (the cloud, its indexes and scales),
# normals, fit (the implicit functions), grid (the band and its values),
# mesh (marching cubes and clean-up), pipeline (reconstruct, Poisson); then
# evaluation (metrics) and synthetic (shapes, the virtual scanner).
add_library(mlsurf
  io/read_off.cpp io/read_obj.cpp io/read_xyz.cpp io/read_ply.cpp io/read_points.cpp io/write_files.cpp io/unfinished_outputs.cpp io/write_grid.cpp
  core/points/point_cloud.cpp core/points/point_index.cpp core/points/cell_index.cpp core/points/hilbert_order.cpp core/points/sorted_points.cpp
  core/points/statistics.cpp core/points/scale_estimation.cpp core/points/outliers.cpp
  core/normals/normals.cpp core/normals/tree_orientation.cpp core/normals/exterior_votes.cpp core/normals/winding_consistency.cpp
  core/normals/orientation_confidence.cpp core/normals/stray_normals.cpp
  core/fit/weights.cpp core/fit/constraints.cpp core/fit/mls_options.cpp core/fit/mls_construction.cpp
  core/fit/local_fit.cpp core/fit/far_field.cpp core/fit/hole_cap.cpp core/fit/mls_implicit_function.cpp
  core/fit/csrbf.cpp core/fit/partition_of_unity.cpp core/fit/rbf.cpp core/fit/robust_fits.cpp core/fit/site_kernel_dispatch.cpp core/fit/winding_number.cpp
  core/fit/zero_set_projection.cpp core/fit/sites_on_request.cpp
  core/grid/grid.cpp core/grid/grid_values.cpp core/grid/narrow_band.cpp core/grid/far_field_pockets.cpp core/grid/handle_refit.cpp
  core/mesh/marching_cubes.cpp core/mesh/mesh_topology.cpp core/mesh/post_process.cpp core/mesh/small_handles.cpp
  core/pipeline/reconstruct.cpp core/pipeline/poisson.cpp core/pipeline/peak_memory.cpp core/pipeline/band_sharing.cpp
  core/evaluation/metrics.cpp core/evaluation/mesh_sampling.cpp
  core/synthetic/shapes.cpp core/synthetic/virtual_scan.cpp
  core/projection/projection_options.cpp core/projection/mls_projection.cpp core/projection/point_set_projection.cpp
)
add_library(mlsurf::mlsurf ALIAS mlsurf)
target_include_directories(mlsurf PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The public headers need CGAL's kernel only; Eigen and OpenMP stay inside
# (a static library still links them: find_dependency in mlsurfConfig.cmake).
target_link_libraries(mlsurf PUBLIC CGAL::CGAL PRIVATE Eigen3::Eigen OpenMP::OpenMP_CXX)
# -fno-math-errno: nothing here reads errno, and without it GCC cannot
# vectorise a loop that takes a square root (the MLS weights).
# -Wno-psabi: vectors of four doubles pass between functions of one file only.
target_compile_options(mlsurf PRIVATE -Wall -Wextra -fno-math-errno -Wno-psabi)
mlsurf_precompile(mlsurf)

# The site kernels (core/fit/site_kernels.cpp), once per instruction set, each in
# its own namespace; core/fit/site_kernel_dispatch.cpp picks the widest the CPU
# runs. Without CGAL's -frounding-math, and without template instances of
# their own (-fno-implicit-templates), so no wider code can stand in for
# another object's copy of an inline function. Only optimised builds get the
# wider versions: at -O0 even trivial inline functions are emitted out of line.
# So do GCC's only: other compilers lack -fno-implicit-inline-templates.
set(site_kernel_sets baseline)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND NOT CMAKE_BUILD_TYPE STREQUAL "Debug"
   AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND site_kernel_sets avx2 avx512)
endif()
set(site_kernel_flags_baseline -Wno-psabi)  # its four-double vectors never cross a file's boundary
set(site_kernel_flags_avx2 -mavx2 -mfma)
set(site_kernel_flags_avx512 -mavx2 -mfma -mavx512f -mavx512vl -mavx512dq -mprefer-vector-width=512)
foreach(set IN LISTS site_kernel_sets)
  add_library(mlsurf_site_kernels_${set} OBJECT core/fit/site_kernels.cpp)
  target_compile_definitions(mlsurf_site_kernels_${set} PRIVATE MLSURF_SITE_KERNELS_ISA=${set})
  target_include_directories(mlsurf_site_kernels_${set} PRIVATE ${PROJECT_SOURCE_DIR}/include)
  target_compile_options(mlsurf_site_kernels_${set} PRIVATE -Wall -Wextra -fno-math-errno -fno-rounding-math
                         ${site_kernel_flags_${set}})
  if(NOT set STREQUAL "baseline")
    target_compile_options(mlsurf_site_kernels_${set} PRIVATE -fno-implicit-templates -fno-implicit-inline-templates)
    string(TOUPPER ${set} upper)
    target_compile_definitions(mlsurf PRIVATE MLSURF_SITE_KERNELS_${upper})
  endif()
  set_target_properties(mlsurf_site_kernels_${set} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_sources(mlsurf PRIVATE $<TARGET_OBJECTS:mlsurf_site_kernels_${set}>)
endforeach()
set_target_properties(mlsurf PROPERTIES POSITION_INDEPENDENT_CODE ON)
install(TARGETS mlsurf EXPORT mlsurfTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

# What mlsurf and mlsurf-view share: argument parsing, inputs, options.
add_library(mlsurf_cli_common STATIC cli/arguments.cpp cli/outputs.cpp cli/input.cpp cli/run_options.cpp cli/normals.cpp)
target_link_libraries(mlsurf_cli_common PUBLIC mlsurf)
target_compile_options(mlsurf_cli_common PRIVATE -Wall -Wextra)
target_link_libraries(mlsurf_cli_common PRIVATE Eigen3::Eigen)  # for the precompiled header
mlsurf_precompile(mlsurf_cli_common)

add_executable(mlsurf_cli cli/main.cpp cli/info.cpp cli/reconstruct.cpp cli/sample.cpp cli/scan.cpp cli/metrics.cpp
  cli/smooth.cpp cli/resample.cpp cli/projection_arguments.cpp
  cli/compare.cpp cli/huge_pages.cpp cli/viewer_process.cpp)
set_target_properties(mlsurf_cli PROPERTIES OUTPUT_NAME mlsurf)
target_link_libraries(mlsurf_cli PRIVATE mlsurf_cli_common Eigen3::Eigen OpenMP::OpenMP_CXX)
target_compile_definitions(mlsurf_cli PRIVATE MLSURF_VERSION="${PROJECT_VERSION}")
target_compile_options(mlsurf_cli PRIVATE -Wall -Wextra)
mlsurf_precompile(mlsurf_cli)
install(TARGETS mlsurf_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The viewer is its own program beside mlsurf (cli/viewer_process.h says why);
# `mlsurf view` and compare's pictures start it, so building mlsurf builds it.
if(MLSURF_BUILD_VIEWER)
  add_library(mlsurf_viewer STATIC viewer/pipeline.cpp viewer/background_worker.cpp viewer/scene.cpp
    viewer/camera.cpp viewer/renderer.cpp viewer/gl_context.cpp viewer/picture.cpp viewer/viewer_app.cpp)
  target_link_libraries(mlsurf_viewer PUBLIC mlsurf_cli_common Eigen3::Eigen PkgConfig::MLSURF_VIEWER_DEPS Threads::Threads)
  target_include_directories(mlsurf_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})  # "viewer/scene.h", for its tests
  target_compile_options(mlsurf_viewer PRIVATE -Wall -Wextra)
  mlsurf_precompile(mlsurf_viewer)
  add_executable(mlsurf_view_cli cli/view_main.cpp cli/view.cpp)
  set_target_properties(mlsurf_view_cli PROPERTIES OUTPUT_NAME mlsurf-view)
  target_link_libraries(mlsurf_view_cli PRIVATE mlsurf_cli_common mlsurf_viewer)
  target_compile_options(mlsurf_view_cli PRIVATE -Wall -Wextra)
  add_dependencies(mlsurf_cli mlsurf_view_cli)
  install(TARGETS mlsurf_view_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# mlsurf-mpi: reconstruct across MPI ranks (mpi/main.cpp), built where MPI is found.
if(MPI_CXX_FOUND)
  add_executable(mlsurf_mpi mpi/main.cpp cli/reconstruct.cpp)
  set_target_properties(mlsurf_mpi PROPERTIES OUTPUT_NAME mlsurf-mpi)
  target_include_directories(mlsurf_mpi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(mlsurf_mpi PRIVATE mlsurf_cli_common MPI::MPI_CXX OpenMP::OpenMP_CXX)
  target_compile_options(mlsurf_mpi PRIVATE -Wall -Wextra)
  install(TARGETS mlsurf_mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

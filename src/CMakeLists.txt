add_library(mlsurf
  io/read_off.cpp io/read_obj.cpp io/read_xyz.cpp io/read_ply.cpp io/read_points.cpp io/write_files.cpp io/write_grid.cpp
  core/point_index.cpp core/statistics.cpp core/scale_estimation.cpp core/outliers.cpp core/weights.cpp core/constraints.cpp
  core/mls_implicit_function.cpp core/shapes.cpp core/grid.cpp core/grid_values.cpp core/narrow_band.cpp
  core/normals.cpp core/exterior_votes.cpp core/robust_fits.cpp core/site_kernels.cpp core/cell_index.cpp core/hilbert_order.cpp core/mesh_sampling.cpp core/virtual_scan.cpp core/far_field_pockets.cpp core/winding_number.cpp core/marching_cubes.cpp core/mesh_topology.cpp core/post_process.cpp core/reconstruct.cpp core/poisson.cpp core/metrics.cpp core/peak_memory.cpp
)
add_library(mlsurf::mlsurf ALIAS mlsurf)
target_include_directories(mlsurf PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(mlsurf PUBLIC CGAL::CGAL Eigen3::Eigen OpenMP::OpenMP_CXX)
# -fno-math-errno: nothing here reads errno, and without it GCC cannot
# vectorise a loop that takes a square root (the MLS weights).
target_compile_options(mlsurf PRIVATE -Wall -Wextra -fno-math-errno)
# The site loops (no CGAL inside) without CGAL's -frounding-math, and eight
# doubles wide where the building CPU has AVX-512: see the file.
set(site_kernel_options -fno-rounding-math)
if(MLSURF_NATIVE_AVX512)
  list(APPEND site_kernel_options -mavx512f -mavx512vl -mavx512dq -mprefer-vector-width=512)
endif()
set_source_files_properties(core/site_kernels.cpp PROPERTIES COMPILE_OPTIONS "${site_kernel_options}")
set_target_properties(mlsurf PROPERTIES POSITION_INDEPENDENT_CODE ON)
install(TARGETS mlsurf EXPORT mlsurfTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

# What mlsurf and mlsurf-view share: argument parsing, inputs, options.
add_library(mlsurf_cli_common STATIC cli/arguments.cpp cli/outputs.cpp cli/input.cpp cli/reconstruction_options.cpp cli/normals.cpp)
target_link_libraries(mlsurf_cli_common PUBLIC mlsurf)
target_compile_options(mlsurf_cli_common PRIVATE -Wall -Wextra)

add_executable(mlsurf_cli cli/main.cpp cli/info.cpp cli/reconstruct.cpp cli/sample.cpp cli/scan.cpp cli/metrics.cpp
  cli/compare.cpp cli/huge_pages.cpp cli/viewer_process.cpp)
set_target_properties(mlsurf_cli PROPERTIES OUTPUT_NAME mlsurf)
target_link_libraries(mlsurf_cli PRIVATE mlsurf_cli_common)
target_compile_definitions(mlsurf_cli PRIVATE MLSURF_VERSION="${PROJECT_VERSION}")
target_compile_options(mlsurf_cli PRIVATE -Wall -Wextra)
install(TARGETS mlsurf_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The viewer is its own program beside mlsurf (cli/viewer_process.h says why);
# `mlsurf view` and compare's pictures start it, so building mlsurf builds it.
if(MLSURF_BUILD_VIEWER)
  add_library(mlsurf_viewer STATIC viewer/pipeline.cpp viewer/background_worker.cpp viewer/scene.cpp
    viewer/camera.cpp viewer/renderer.cpp viewer/gl_context.cpp viewer/picture.cpp viewer/viewer_app.cpp)
  target_link_libraries(mlsurf_viewer PUBLIC mlsurf PkgConfig::MLSURF_VIEWER_DEPS Threads::Threads)
  target_compile_options(mlsurf_viewer PRIVATE -Wall -Wextra)
  add_executable(mlsurf_view_cli cli/view_main.cpp cli/view.cpp)
  set_target_properties(mlsurf_view_cli PROPERTIES OUTPUT_NAME mlsurf-view)
  target_link_libraries(mlsurf_view_cli PRIVATE mlsurf_cli_common mlsurf_viewer)
  target_compile_options(mlsurf_view_cli PRIVATE -Wall -Wextra)
  add_dependencies(mlsurf_cli mlsurf_view_cli)
  install(TARGETS mlsurf_view_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

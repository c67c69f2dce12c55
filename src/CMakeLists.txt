add_library(mlsurf
  io/read_off.cpp io/read_obj.cpp io/read_xyz.cpp io/read_ply.cpp io/read_points.cpp io/write_files.cpp io/write_grid.cpp
  core/point_index.cpp core/statistics.cpp core/weights.cpp core/constraints.cpp
  core/mls_implicit_function.cpp core/shapes.cpp core/grid.cpp core/grid_values.cpp core/narrow_band.cpp
  core/normals.cpp core/exterior_votes.cpp core/robust_fits.cpp core/site_kernels.cpp core/cell_index.cpp core/mesh_sampling.cpp core/far_field_pockets.cpp core/winding_number.cpp core/marching_cubes.cpp core/mesh_topology.cpp core/post_process.cpp core/reconstruct.cpp core/poisson.cpp core/metrics.cpp core/peak_memory.cpp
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

add_executable(mlsurf_cli cli/main.cpp cli/arguments.cpp cli/input.cpp cli/info.cpp cli/reconstruct.cpp
  cli/normals.cpp cli/sample.cpp cli/reconstruction_options.cpp cli/metrics.cpp cli/compare.cpp cli/view.cpp cli/huge_pages.cpp)
set_target_properties(mlsurf_cli PROPERTIES OUTPUT_NAME mlsurf)
target_link_libraries(mlsurf_cli PRIVATE mlsurf)
target_compile_definitions(mlsurf_cli PRIVATE MLSURF_VERSION="${PROJECT_VERSION}")
target_compile_options(mlsurf_cli PRIVATE -Wall -Wextra)
if(MLSURF_BUILD_VIEWER)
  add_library(mlsurf_viewer STATIC viewer/pipeline.cpp viewer/background_worker.cpp viewer/scene.cpp
    viewer/camera.cpp viewer/renderer.cpp viewer/gl_context.cpp viewer/picture.cpp viewer/viewer_app.cpp)
  target_link_libraries(mlsurf_viewer PUBLIC mlsurf PkgConfig::MLSURF_VIEWER_DEPS Threads::Threads)
  target_compile_options(mlsurf_viewer PRIVATE -Wall -Wextra)
  target_compile_definitions(mlsurf_cli PRIVATE MLSURF_HAVE_VIEWER)
  target_link_libraries(mlsurf_cli PRIVATE mlsurf_viewer)
endif()
install(TARGETS mlsurf_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

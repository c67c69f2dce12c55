find_package(GTest REQUIRED)
include(GoogleTest)

# Third-party data lives beside the project checkout; tests skip without it.
set(MLSURF_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Folder of the shared test data")

# The helpers every suite shares, compiled once (each copy took as long as a
# suite: CGAL's and GoogleTest's headers). Internal headers the tests use
# need Eigen, and tests set OpenMP thread counts; every suite compiles with
# these same flags, so all share its precompiled header.
add_library(mlsurf_test_support STATIC test_support.cpp)
target_link_libraries(mlsurf_test_support PUBLIC mlsurf Eigen3::Eigen OpenMP::OpenMP_CXX GTest::gtest)
target_compile_definitions(mlsurf_test_support PUBLIC MLSURF_SHARED_DATA="${MLSURF_SHARED_DATA}")
mlsurf_precompile(mlsurf_test_support <gtest/gtest.h>)

function(mlsurf_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE mlsurf_test_support GTest::gtest_main)
  if(MLSURF_PRECOMPILE_HEADERS)
    target_precompile_headers(${name} REUSE_FROM mlsurf_test_support)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

mlsurf_test(test_io)
mlsurf_test(test_point_index)
mlsurf_test(test_cell_index)
mlsurf_test(test_hilbert_order)
mlsurf_test(test_site_kernels)
mlsurf_test(test_cgal_entry_points)
mlsurf_test(test_small_ldlt)
mlsurf_test(test_weights)
mlsurf_test(test_constraints)
mlsurf_test(test_mls_implicit_function)
mlsurf_test(test_hole_cap)
mlsurf_test(test_cgal_mesher)
mlsurf_test(test_grid)
mlsurf_test(test_narrow_band)
mlsurf_test(test_grid_values)
mlsurf_test(test_far_field_pockets)
mlsurf_test(test_marching_cubes)
mlsurf_test(test_mesh_topology)
mlsurf_test(test_small_handles)
mlsurf_test(test_handle_refit)
mlsurf_test(test_normals)
mlsurf_test(test_winding_consistency)
mlsurf_test(test_robust_methods)
mlsurf_test(test_rbf)
mlsurf_test(test_partition_of_unity)
mlsurf_test(test_mesh_sampling)
mlsurf_test(test_virtual_scan)
mlsurf_test(test_scale_estimation)
mlsurf_test(test_automatic_method)
mlsurf_test(test_outliers)
mlsurf_test(test_stray_normals)
mlsurf_test(test_band_sharing)
mlsurf_test(test_projection)
mlsurf_test(test_reconstruct)
mlsurf_test(test_poisson)
mlsurf_test(test_metrics)
mlsurf_test(test_run_options)
mlsurf_test(test_namespaces)
target_link_libraries(test_run_options PRIVATE mlsurf_cli_common)
target_include_directories(test_run_options PRIVATE ${PROJECT_SOURCE_DIR}/src)  # "cli/run_options.h"

if(MLSURF_BUILD_VIEWER)
  mlsurf_test(test_viewer_pipeline)
  target_link_libraries(test_viewer_pipeline PRIVATE mlsurf_viewer)
  # OpenGL needs a display: under xvfb-run (scripts/setup installs xvfb) when
  # there is none; the test skips itself when neither is there.
  add_executable(test_viewer_render test_viewer_render.cpp)
  target_link_libraries(test_viewer_render PRIVATE mlsurf_test_support mlsurf_viewer GTest::gtest GTest::gtest_main)
  find_program(XVFB_RUN xvfb-run)
  if(XVFB_RUN)
    add_test(NAME viewer_render COMMAND ${XVFB_RUN} -a -s "-screen 0 1024x768x24" $<TARGET_FILE:test_viewer_render>)
  else()
    add_test(NAME viewer_render COMMAND test_viewer_render)
  endif()
  set(view_test ${CMAKE_COMMAND} -DMLSURF=$<TARGET_FILE:mlsurf_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/view_work
      -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_view_test.cmake)
  if(XVFB_RUN)
    add_test(NAME cli_view COMMAND ${XVFB_RUN} -a -s "-screen 0 1024x768x24" ${view_test})
  else()
    add_test(NAME cli_view COMMAND ${view_test})
  endif()
  set_tests_properties(viewer_render cli_view PROPERTIES TIMEOUT 600)
endif()

# The command-line tool, as a user runs it.
add_test(NAME cli COMMAND ${CMAKE_COMMAND} -DMLSURF=$<TARGET_FILE:mlsurf_cli> -DDATA=${MLSURF_SHARED_DATA}
         -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.cmake)

# Hostile files, geometry, options, outputs, signals and concurrent runs,
# across every command: exit code, message, nothing left behind.
add_test(NAME bad_input_table COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_input_table.sh $<TARGET_FILE:mlsurf_cli>
         ${CMAKE_CURRENT_BINARY_DIR}/bad_input_work)

# cmake --install into a temporary prefix, then build outside projects
# against it: a consumer, and the examples, each run on a small input; and a
# mixed CGAL/mlsurf program under valgrind (scripts/setup installs it;
# without it the program runs plain).
find_program(MLSURF_VALGRIND valgrind)
add_test(NAME install_and_consume COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
         -DCONSUMER=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install_work
         -DEXAMPLES=${PROJECT_SOURCE_DIR}/examples -DVALGRIND=${MLSURF_VALGRIND}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
# The longest test (it builds the examples): first, so the suites fill the
# other core meanwhile instead of waiting for it at the end.
set_tests_properties(install_and_consume PROPERTIES TIMEOUT 900 COST 10000)

# Each public header compiles alone with plain flags.
add_test(NAME public_headers COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_public_headers.sh ${CMAKE_CXX_COMPILER}
         ${PROJECT_SOURCE_DIR}/include ${CMAKE_CURRENT_BINARY_DIR}/public_headers_work)

# The library runs on any x86-64 CPU: wide instructions only in the
# run-time-dispatched site kernels (src/CMakeLists.txt).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND NOT MLSURF_NATIVE AND NOT CMAKE_BUILD_TYPE STREQUAL "Debug")
  add_test(NAME instruction_sets COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_instruction_sets.sh $<TARGET_FILE:mlsurf>)
endif()

# The manual: every option described, every link and picture accounted for,
# no work-log words (test/check_docs.sh).
add_test(NAME docs COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_docs.sh $<TARGET_FILE:mlsurf_cli> ${PROJECT_SOURCE_DIR})

# mlsurf-mpi on 1 to 4 ranks gives the mesh of mlsurf reconstruct, byte for
# byte; a failing rank stops the run with an error and no output.
if(TARGET mlsurf_mpi)
  add_test(NAME mpi_same_mesh COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_same_mesh.sh $<TARGET_FILE:mlsurf_cli>
           $<TARGET_FILE:mlsurf_mpi> ${MPIEXEC_EXECUTABLE} ${MLSURF_SHARED_DATA} ${CMAKE_CURRENT_BINARY_DIR}/mpi_work)
  set_tests_properties(mpi_same_mesh PROPERTIES TIMEOUT 600)
endif()

# Built in mlsurf's tree (MLSURF_BUILD_EXAMPLES), or alone against an
# installed mlsurf, as a user's project would be (the install test does so).
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.16)
  project(mlsurf_examples LANGUAGES CXX)
  find_package(mlsurf REQUIRED)
  set(mlsurf_library mlsurf::mlsurf)
else()
  set(mlsurf_library mlsurf)
endif()
find_package(CGAL REQUIRED)
include(CGAL_Eigen3_support)  # CGAL's Poisson in mls_and_poisson
set(examples reconstruct_file cgal_surface_mesher evaluate_function
    point_set_to_surface_mesh pairs_with_property_maps simple_cartesian tetrahedral_mesh mls_and_poisson)
foreach(example IN LISTS examples)
  add_executable(example_${example} ${example}.cpp)
  target_link_libraries(example_${example} PRIVATE ${mlsurf_library})
endforeach()
target_link_libraries(example_mls_and_poisson PRIVATE CGAL::Eigen3_support)

# Each example on a small input: 3000 samples of the built-in torus's mesh.
if(MLSURF_BUILD_TESTS AND TARGET mlsurf_cli)
  set(example_commands)
  foreach(example IN LISTS examples)
    list(APPEND example_commands $<TARGET_FILE:example_${example}>)
  endforeach()
  add_test(NAME examples COMMAND ${CMAKE_COMMAND} -DMLSURF=$<TARGET_FILE:mlsurf_cli> "-DEXAMPLES=${example_commands}"
           -DWORK=${CMAKE_CURRENT_BINARY_DIR}/examples_work -P ${CMAKE_CURRENT_SOURCE_DIR}/run_examples.cmake)
  set_tests_properties(examples PROPERTIES TIMEOUT 600)
endif()

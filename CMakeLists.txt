cmake_minimum_required(VERSION 3.16)
project(mlsurf VERSION 0.1.0 LANGUAGES CXX)

set(MLSURF_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(MLSURF_TOP_LEVEL ON)
endif()

option(MLSURF_BUILD_TESTS "Build the GoogleTest suite" ${MLSURF_TOP_LEVEL})
option(MLSURF_BUILD_EXAMPLES "Build the example programs" ${MLSURF_TOP_LEVEL})
option(MLSURF_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${MLSURF_TOP_LEVEL})
# `mlsurf view` and the pictures in `mlsurf compare` reports; built when GLFW,
# Dear ImGui, libepoxy and stb are found (scripts/setup installs them).
option(MLSURF_BUILD_VIEWER "Build the interactive viewer (mlsurf view)" ${MLSURF_TOP_LEVEL})
# The library is built for its target's baseline, so that it runs wherever a
# consumer's program does and lends no wider code to it; the site kernels
# come in AVX2 and AVX-512 versions chosen at run time (src/CMakeLists.txt).
# -march=native is for local experiments only: its library runs on the
# building CPU alone.
option(MLSURF_NATIVE "Optimise all of mlsurf for the building machine's CPU (-march=native)" OFF)
# CGAL's kernel header alone takes about 7 s to parse, most of a small file's
# compile time: each target parses it (and Eigen) once, into a precompiled
# header its files share (mlsurf_precompile()).
option(MLSURF_PRECOMPILE_HEADERS "Precompile CGAL's kernel and Eigen once per target" ON)
function(mlsurf_precompile target)
  if(MLSURF_PRECOMPILE_HEADERS)
    target_precompile_headers(${target} PRIVATE <CGAL/Exact_predicates_inexact_constructions_kernel.h> <Eigen/Dense>
                              ${ARGN})
  endif()
endfunction()
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

if(MLSURF_NATIVE)
  add_compile_options(-march=native -mno-avx512f)  # GCC 12 warns throughout Eigen's AVX-512 code
endif()

find_package(CGAL 5.5 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.66 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
# Optional: mlsurf-mpi, reconstruct across MPI ranks, is built where MPI is found.
find_package(MPI COMPONENTS CXX)

include(GNUInstallDirs)

if(MLSURF_BUILD_VIEWER)
  find_package(PkgConfig)
  if(PKG_CONFIG_FOUND)
    pkg_check_modules(MLSURF_VIEWER_DEPS IMPORTED_TARGET glfw3 epoxy imgui stb)
  endif()
  find_package(Threads)
  if(NOT MLSURF_VIEWER_DEPS_FOUND OR NOT Threads_FOUND)
    message(WARNING "mlsurf: the viewer is not built: install libglfw3-dev libimgui-dev libepoxy-dev libstb-dev")
    set(MLSURF_BUILD_VIEWER OFF)
  endif()
endif()

add_subdirectory(src)

if(MLSURF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
if(MLSURF_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(MLSURF_BUILD_BENCHMARKS)
  add_subdirectory(benchmark)
endif()

# The API reference of the public headers (Debian's doxygen; scripts/setup
# installs it): `cmake --build build --target doc` makes build/doc/api/html,
# and ctest api_reference fails on any Doxygen warning.
find_program(MLSURF_DOXYGEN doxygen)
if(MLSURF_DOXYGEN)
  set(MLSURF_DOC_OUTPUT ${PROJECT_BINARY_DIR}/doc/api)
  configure_file(doc/Doxyfile.in ${PROJECT_BINARY_DIR}/doc/Doxyfile @ONLY)
  add_custom_target(doc COMMAND ${MLSURF_DOXYGEN} ${PROJECT_BINARY_DIR}/doc/Doxyfile
                    COMMENT "API reference in ${MLSURF_DOC_OUTPUT}/html" VERBATIM)
  if(MLSURF_BUILD_TESTS)
    add_test(NAME api_reference COMMAND ${MLSURF_DOXYGEN} ${PROJECT_BINARY_DIR}/doc/Doxyfile)
  endif()
endif()

# Installed CMake package: find_package(mlsurf) + mlsurf::mlsurf.
include(CMakePackageConfigHelpers)
install(DIRECTORY include/mlsurf DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT mlsurfTargets NAMESPACE mlsurf::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mlsurf)
configure_package_config_file(cmake/mlsurfConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/mlsurfConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mlsurf)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/mlsurfConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mlsurfConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/mlsurfConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mlsurf)

# mlsurf's readers and writers under AddressSanitizer and
# UndefinedBehaviorSanitizer: a libFuzzer target per reader, and the I/O test
# suite. A project of its own since it needs clang (Debian's clang, with its
# libFuzzer runtime):
#   cmake -S test/fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++
#   cmake --build build-fuzz && (cd build-fuzz && ctest)
# ctest runs every fuzz target once over its seed corpus (corpus/FORMAT), as
# a regression test, and the I/O suite; scripts/fuzz fuzzes for a given time.
# The targets compile the I/O sources themselves, so nothing else of mlsurf
# is built.
cmake_minimum_required(VERSION 3.16)
project(mlsurf_fuzz CXX)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang: -DCMAKE_CXX_COMPILER=clang++")
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
find_package(CGAL 5.5 REQUIRED)

set(mlsurf_root ${CMAKE_CURRENT_SOURCE_DIR}/../..)
set(reader_sources
  ${mlsurf_root}/src/io/read_points.cpp ${mlsurf_root}/src/io/read_off.cpp
  ${mlsurf_root}/src/io/read_obj.cpp ${mlsurf_root}/src/io/read_ply.cpp
  ${mlsurf_root}/src/io/read_xyz.cpp ${mlsurf_root}/src/core/points/point_cloud.cpp)
set(sanitizers -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

# The readers once, shared by the four targets.
add_library(mlsurf_fuzz_readers OBJECT ${reader_sources})
target_include_directories(mlsurf_fuzz_readers PUBLIC ${mlsurf_root}/include ${mlsurf_root}/src)
target_compile_options(mlsurf_fuzz_readers PUBLIC ${sanitizers})
target_link_libraries(mlsurf_fuzz_readers PUBLIC CGAL::CGAL)

enable_testing()
foreach(format off obj ply xyz)
  add_executable(fuzz_${format} fuzz_reader.cpp)
  target_compile_definitions(fuzz_${format} PRIVATE MLSURF_FUZZ_EXTENSION="${format}")
  target_link_libraries(fuzz_${format} PRIVATE mlsurf_fuzz_readers)
  target_link_options(fuzz_${format} PRIVATE ${sanitizers})
  # -runs=0: each corpus file once, then stop.
  add_test(NAME fuzz_${format}_corpus
           COMMAND fuzz_${format} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${format})
  set_tests_properties(fuzz_${format}_corpus PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1")
endforeach()

# The I/O suite (test/test_io.cpp) under AddressSanitizer and
# UndefinedBehaviorSanitizer, on the same sources: the writers, the
# signal-safe outputs and the readers' tests, without the rest of the library.
find_package(GTest REQUIRED)
add_executable(test_io_sanitized ${mlsurf_root}/test/test_io.cpp ${mlsurf_root}/test/test_support.cpp
               ${mlsurf_root}/src/io/write_files.cpp ${mlsurf_root}/src/io/write_grid.cpp
               ${mlsurf_root}/src/io/unfinished_outputs.cpp ${mlsurf_root}/src/core/synthetic/shapes.cpp
               ${mlsurf_root}/src/core/grid/grid_values.cpp ${mlsurf_root}/src/core/pipeline/band_sharing.cpp
               $<TARGET_OBJECTS:mlsurf_fuzz_readers>)
set(plain_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
target_include_directories(test_io_sanitized PRIVATE ${mlsurf_root}/include ${mlsurf_root}/src)
target_compile_definitions(test_io_sanitized PRIVATE MLSURF_SHARED_DATA="${mlsurf_root}/../shared/data")
target_compile_options(test_io_sanitized PRIVATE ${plain_sanitizers})
target_link_options(test_io_sanitized PRIVATE ${plain_sanitizers})
target_link_libraries(test_io_sanitized PRIVATE CGAL::CGAL GTest::gtest_main)
add_test(NAME io_sanitized COMMAND test_io_sanitized)
set_tests_properties(io_sanitized PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1;UBSAN_OPTIONS=print_stacktrace=1")

# cmake --install the built project into a temporary prefix, then configure,
# build and run an outside project that finds it with find_package(mlsurf):
# the consumer, the examples (EXAMPLES, their folder), and CGAL's jet normals
# beside mlsurf's under valgrind (VALGRIND).
file(REMOVE_RECURSE "${WORK}")
execute_process(COMMAND ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${WORK}/prefix"
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed")
endif()
foreach(file include/mlsurf/reconstruct.h bin/mlsurf)
  if(NOT EXISTS "${WORK}/prefix/${file}")
    message(FATAL_ERROR "not installed: ${file}")
  endif()
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} -S "${CONSUMER}" -B "${WORK}/build" -DCMAKE_BUILD_TYPE=Release
                        "-DCMAKE_PREFIX_PATH=${WORK}/prefix" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the consumer did not configure against the installed package")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build "${WORK}/build" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the consumer did not build")
endif()
execute_process(COMMAND "${WORK}/build/consumer" RESULT_VARIABLE rc OUTPUT_VARIABLE out)
message(STATUS "consumer: ${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the consumer ran but did not get a watertight mesh")
endif()

# The examples, built alone against the installed package as a user's
# project, then each run on a small input.
execute_process(COMMAND ${CMAKE_COMMAND} -S "${EXAMPLES}" -B "${WORK}/examples" -DCMAKE_BUILD_TYPE=Release
                        "-DCMAKE_PREFIX_PATH=${WORK}/prefix" RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the examples did not configure against the installed package")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build "${WORK}/examples" --parallel 2 RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the examples did not build against the installed package:\n${out}")
endif()
file(GLOB example_programs "${WORK}/examples/example_*")
execute_process(COMMAND ${CMAKE_COMMAND} "-DMLSURF=${WORK}/prefix/bin/mlsurf" "-DEXAMPLES=${example_programs}"
                        "-DWORK=${WORK}/examples_run" -P "${EXAMPLES}/run_examples.cmake" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "an example failed")
endif()

# CGAL's jet normals and mlsurf's in one program, under a memory checker.
set(checker)
if(VALGRIND)
  set(checker ${VALGRIND} --error-exitcode=3 --quiet)
endif()
execute_process(COMMAND ${checker} "${WORK}/build/mixed_jet" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "mixed_jet: ${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "CGAL's and mlsurf's jet normals in one program failed (exit ${rc})")
endif()

# `mlsurf view --screenshot` and the pictures of `mlsurf compare`, as a user
# runs them without a screen (ctest wraps this script in xvfb-run).
include(${CMAKE_CURRENT_LIST_DIR}/cli_support.cmake)

function(expect_png path)
  if(NOT EXISTS "${path}")
    message(FATAL_ERROR "no picture ${path}")
  endif()
  file(READ "${path}" signature LIMIT 8 HEX)
  if(NOT signature STREQUAL "89504e470d0a1a0a")
    message(FATAL_ERROR "${path} is not a PNG file")
  endif()
endfunction()

run(0 out view --help)
expect_text("${out}" "usage: mlsurf view")

foreach(view 1 2 3 4)
  run(0 out view builtin:torus:3000 --view ${view} --normals --resolution 48 --size 240x160
      --screenshot "${WORK}/view${view}.png")
  expect_png("${WORK}/view${view}.png")
endforeach()
run(0 out view builtin:torus:4000 --second poisson --wireframe --resolution 48 --size 480x200
    --screenshot "${WORK}/pair.png")
expect_png("${WORK}/pair.png")

# A mesh file as it is, framed on a given box (how compare draws).
run(0 out reconstruct builtin:torus:3000 -o "${WORK}/torus.off" --resolution 40)
run(0 out view --mesh "${WORK}/torus.off" --frame -2,-2,-1,2,2,1 --size 200x150 --screenshot "${WORK}/mesh.png")
expect_png("${WORK}/mesh.png")
run(FAIL out view --mesh "${WORK}/torus.off")
expect_text("${out}" "^mlsurf view: error: --mesh draws a picture: give --screenshot PNG too")
run(FAIL out view --mesh "${WORK}/torus.off" --frame 1,2,3 --screenshot "${WORK}/bad.png")
expect_text("${out}" "bad --frame '1,2,3'")
run(FAIL out view builtin:torus:3000 --frame 0,0,0,1,1,1 --screenshot "${WORK}/bad.png")
expect_text("${out}" "--frame belongs to --mesh")

# Impossible requests fail and write nothing.
run(FAIL out view builtin:torus:3000 --size 10x10 --screenshot "${WORK}/bad.png")
expect_text("${out}" "16..8192")
run(FAIL out view builtin:torus:3000 --view 7 --screenshot "${WORK}/bad.png")
run(FAIL out view builtin:torus:3000 --second magic --screenshot "${WORK}/bad.png")
run(FAIL out view builtin:torus:3000 --slice 4,0.5 --screenshot "${WORK}/bad.png")
run(FAIL out view "${WORK}/missing.ply" --screenshot "${WORK}/bad.png")
run(FAIL out view builtin:torus:3000 --screenshot "${WORK}/no/such/folder/bad.png")
expect_text("${out}" "no folder")
if(EXISTS "${WORK}/bad.png")
  message(FATAL_ERROR "a refused screenshot left a file")
endif()

# compare puts a picture of each method's mesh into its report.
run(0 out compare builtin:torus:3000 --methods constraint,normal --resolution 48 -o "${WORK}/compare")
expect_png("${WORK}/compare/constraint.png")
expect_png("${WORK}/compare/normal.png")
file(READ "${WORK}/compare/report.md" markdown)
if(NOT markdown MATCHES "!\\[normal\\]\\(normal.png\\)")
  message(FATAL_ERROR "report.md does not show the pictures:\n${markdown}")
endif()
run(0 out compare builtin:torus:3000 --methods normal --resolution 48 --no-pictures -o "${WORK}/plain")
if(EXISTS "${WORK}/plain/normal.png")
  message(FATAL_ERROR "--no-pictures still drew one")
endif()

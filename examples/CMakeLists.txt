foreach(example reconstruct_file cgal_surface_mesher evaluate_function)
  add_executable(example_${example} ${example}.cpp)
  target_link_libraries(example_${example} PRIVATE mlsurf)
endforeach()

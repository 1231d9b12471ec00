# Command-line tools. `teapour` is the headless runner (run, check).
add_executable(teapour teapour_main.cpp)
target_link_libraries(teapour PRIVATE sph_solver)
set_target_properties(teapour PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

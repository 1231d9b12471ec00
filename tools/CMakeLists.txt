# Command-line tools. `teapour` is the headless runner (run, check).
add_executable(teapour teapour_main.cpp)
target_link_libraries(teapour PRIVATE sph_solver)
set_target_properties(teapour PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# CLI11 (Debian libcli11-dev) is header-only; every program takes its shared flags from cli_options.h.
find_package(CLI11 REQUIRED)
target_link_libraries(teapour PRIVATE CLI11::CLI11)

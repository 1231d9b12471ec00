# libFuzzer targets (SPH_FUZZ, Clang): each links libFuzzer's main; the library they call is built with
# -fsanitize=fuzzer-no-link, so its branches count as coverage. tools/fuzz.sh runs them from the starting
# corpora in corpus/ for a fixed time.
add_executable(fuzz_scene fuzz_scene.cpp)
target_link_libraries(fuzz_scene PRIVATE sph_solver)
add_executable(fuzz_checkpoint fuzz_checkpoint.cpp)
target_link_libraries(fuzz_checkpoint PRIVATE sph_solver)
add_executable(fuzz_input_log fuzz_input_log.cpp)
target_link_libraries(fuzz_input_log PRIVATE sph_solver)
add_executable(fuzz_stl fuzz_stl.cpp)
target_link_libraries(fuzz_stl PRIVATE sph_solver)
find_package(CLI11 REQUIRED)
add_executable(fuzz_cli fuzz_cli.cpp)
target_link_libraries(fuzz_cli PRIVATE sph_options CLI11::CLI11)
target_include_directories(fuzz_cli PRIVATE ${PROJECT_SOURCE_DIR}/tools)
foreach(t fuzz_scene fuzz_stl fuzz_cli fuzz_checkpoint fuzz_input_log)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
endforeach()

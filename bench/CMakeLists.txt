# Google Benchmark binaries. CI runs each for a few iterations (tools/test.sh); full runs are in PROFILING.md.
find_package(benchmark REQUIRED)

add_executable(sph_bench_neighbors neighbor_bench.cpp fluid_block.h)
target_link_libraries(sph_bench_neighbors PRIVATE sph_solver benchmark::benchmark benchmark::benchmark_main)

add_executable(sph_bench_step step_bench.cpp)
target_link_libraries(sph_bench_step PRIVATE sph_solver benchmark::benchmark benchmark::benchmark_main)

add_executable(sph_bench_pour pour_bench.cpp)
target_link_libraries(sph_bench_pour PRIVATE sph_solver benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(sph_bench_pour PRIVATE SPH_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")

if(SPH_BUILD_RENDER)
  add_executable(sph_bench_render render_bench.cpp)
  target_link_libraries(sph_bench_render PRIVATE sph_render benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(sph_bench_render PRIVATE SPH_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
endif()

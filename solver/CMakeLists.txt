# sph_solver: the SPH library. No GL, no window, no global state.
add_library(sph_solver STATIC
  core/parallel.cpp
  simd/wide.cpp
  particles/particle_store.cpp
  grid/counting_sort.cpp
  grid/cell_grid.cpp
  kernels/lattice_sum.cpp
  colliders/collider.cpp
  colliders/mesh_sdf.cpp
  passes/sph_passes.cpp
  colliders/collide.cpp
  pressure/dfsph_solver.cpp
  effects/effect_registry.cpp
  effects/viscosity_muller2003.cpp
  effects/xsph.cpp
  effects/surface_tension_akinci2013.cpp
  effects/adhesion_akinci2013.cpp
  effects/heat_cleary1999.cpp
  effects/air_grid.cpp
  effects/steam_stam1999.cpp
  emitters/emitter.cpp
  probes/probes.cpp
  io/scene_loader.cpp
  io/frame_writer.cpp
  io/checkpoint.cpp
  io/input_log.cpp
  io/stl_loader.cpp
  geometry/triangle_mesh.cpp
  world.cpp
  world_state.cpp
  step.cpp
)
target_include_directories(sph_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(nlohmann_json REQUIRED)
target_link_libraries(sph_solver PUBLIC sph_options TBB::tbb Threads::Threads PRIVATE nlohmann_json::nlohmann_json)
if(SPH_TASKS STREQUAL "std")
  target_compile_definitions(sph_solver PRIVATE SPH_TASKS_STD=1)
elseif(NOT SPH_TASKS STREQUAL "tbb")
  message(FATAL_ERROR "SPH_TASKS must be tbb or std, not '${SPH_TASKS}'")
endif()

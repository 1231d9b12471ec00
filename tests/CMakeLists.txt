# GoogleTest suite. Fast tests carry the label "fast"; heavier physics runs carry "heavy" (the slowest
# "slow") and still run in the default `ctest` (the whole suite), but `ctest -L fast` gives the quick loop.
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(sph_tests
  test_points.h
  parallel_test.cpp
  wide_test.cpp
  particle_store_test.cpp
  counting_sort_test.cpp
  cell_grid_test.cpp
  test_scenes.h
  kernels_test.cpp
  physics_checks.h
  wcsph_test.cpp
  hard_cases_test.cpp
  dfsph_test.cpp
  mesh_collider_test.cpp
  pour_test.cpp
  scene_loader_test.cpp
  effects_test.cpp
  stl_loader_test.cpp
  probes_test.cpp
)
target_link_libraries(sph_tests PRIVATE sph_solver GTest::gtest GTest::gtest_main)
target_compile_definitions(sph_tests PRIVATE SPH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                             SPH_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
gtest_discover_tests(sph_tests TEST_FILTER "-*Heavy*:*Slow*" PROPERTIES LABELS fast DISCOVERY_TIMEOUT 60)
gtest_discover_tests(sph_tests TEST_FILTER "*Heavy*" TEST_SUFFIX ".heavy" PROPERTIES LABELS heavy DISCOVERY_TIMEOUT 60)
# "Slow": minutes in Release (the 43 k-particle filled pour) or under the sanitizers (the tea settling in
# the cup: 5-16 s in Release, 6 min under ASan + UBSan), so tools/test.sh runs them in the Release pass
# only, not again under the sanitizers (which take ten to twenty times as long).
gtest_discover_tests(sph_tests TEST_FILTER "*Slow*" TEST_SUFFIX ".slow" PROPERTIES LABELS slow DISCOVERY_TIMEOUT 60)

# The command-line runner: help, bad flags and bad scenes give clear messages and exit status 2.
add_test(NAME cli.help COMMAND teapour --help)
set_tests_properties(cli.help PROPERTIES LABELS fast PASS_REGULAR_EXPRESSION "Usage:")
add_test(NAME cli.unknown_option COMMAND teapour run ${PROJECT_SOURCE_DIR}/scenes/dam_break.json --fast)
set_tests_properties(cli.unknown_option PROPERTIES LABELS fast WILL_FAIL TRUE)
add_test(NAME cli.unknown_option_message COMMAND teapour run ${PROJECT_SOURCE_DIR}/scenes/dam_break.json --fast)
set_tests_properties(cli.unknown_option_message PROPERTIES LABELS fast PASS_REGULAR_EXPRESSION "not expected: --fast")
add_test(NAME cli.bad_threads COMMAND teapour run ${PROJECT_SOURCE_DIR}/scenes/dam_break.json --threads -3)
set_tests_properties(cli.bad_threads PROPERTIES LABELS fast PASS_REGULAR_EXPRESSION "--threads: Value -3 not in range 0 to 1024")
add_test(NAME cli.check_bad_scene COMMAND teapour check ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_many.json)
set_tests_properties(cli.check_bad_scene PROPERTIES LABELS fast PASS_REGULAR_EXPRESSION "bad_many.json: /solver/cfl")
add_test(NAME cli.check_good_scene COMMAND teapour check ${PROJECT_SOURCE_DIR}/scenes/dam_break.json)
set_tests_properties(cli.check_good_scene PROPERTIES LABELS fast PASS_REGULAR_EXPRESSION "dam_break.json: OK")
# A short real run: writes frames and the CSV, exits 0.
add_test(NAME cli.run_short COMMAND teapour run ${PROJECT_SOURCE_DIR}/scenes/hydrostatic_tank.json
         --duration 0.05 --quiet --out ${CMAKE_CURRENT_BINARY_DIR}/cli_run)
set_tests_properties(cli.run_short PROPERTIES LABELS fast PASS_REGULAR_EXPRESSION "ms per step:  pose bodies [0-9.]+  sort")

# GL tests: real rendering on Mesa, headless EGL and a GLFW window under Xvfb (tools/test.sh runs ctest
# under xvfb-run; without a display the window test fails, it never skips).
if(SPH_BUILD_RENDER)
  add_executable(sph_render_tests render_test.cpp tea_render_test.cpp test_scenes.h)
  target_link_libraries(sph_render_tests PRIVATE sph_render GTest::gtest GTest::gtest_main)
  target_compile_definitions(sph_render_tests PRIVATE SPH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                                    SPH_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
  gtest_discover_tests(sph_render_tests PROPERTIES LABELS "gl" DISCOVERY_TIMEOUT 60)
  # The two programs end to end: headless frames (EGL) and the viewer in a window (needs the X server).
  add_test(NAME gl.render_frames COMMAND teapour_render ${PROJECT_SOURCE_DIR}/scenes/hydrostatic_tank.json
           --duration 0.2 --fps 10 --width 160 --height 120 --no-mp4 --out ${CMAKE_CURRENT_BINARY_DIR}/gl_frames)
  set_tests_properties(gl.render_frames PROPERTIES LABELS gl PASS_REGULAR_EXPRESSION "GL errors: 0")
  add_test(NAME gl.viewer_window COMMAND teapour_view ${PROJECT_SOURCE_DIR}/scenes/hydrostatic_tank.json
           --quit-after 2 --screenshot ${CMAKE_CURRENT_BINARY_DIR}/viewer.png)
  set_tests_properties(gl.viewer_window PROPERTIES LABELS gl PASS_REGULAR_EXPRESSION "viewer.png")
  add_test(NAME gl.render_spheres_frames COMMAND teapour_render ${PROJECT_SOURCE_DIR}/scenes/hydrostatic_tank.json
           --look spheres --duration 0.1 --fps 10 --width 160 --height 120 --no-mp4 --out ${CMAKE_CURRENT_BINARY_DIR}/gl_sphere_frames)
  set_tests_properties(gl.render_spheres_frames PROPERTIES LABELS gl PASS_REGULAR_EXPRESSION "GL errors: 0")
  add_test(NAME gl.render_bad_quality COMMAND teapour_render ${PROJECT_SOURCE_DIR}/scenes/dam_break.json --quality ultra)
  set_tests_properties(gl.render_bad_quality PROPERTIES LABELS gl PASS_REGULAR_EXPRESSION "--quality: ultra not in {offline,realtime}")
  add_test(NAME gl.render_bad_option COMMAND teapour_render ${PROJECT_SOURCE_DIR}/scenes/dam_break.json --width 3)
  set_tests_properties(gl.render_bad_option PROPERTIES LABELS gl PASS_REGULAR_EXPRESSION "--width: Value 3 not in range 16 to 8192")
endif()

# A mesh collider whose STL is missing: the run stops before simulating and names the resolved path.
add_test(NAME cli.missing_mesh COMMAND teapour run ${CMAKE_CURRENT_SOURCE_DIR}/data/mesh_missing_file.json --quiet
         --out ${CMAKE_CURRENT_BINARY_DIR}/cli_missing_mesh)
set_tests_properties(cli.missing_mesh PROPERTIES LABELS fast PASS_REGULAR_EXPRESSION "does_not_exist.stl: cannot open the STL file")

# Include boundaries (tools/check_includes.py): the tree has no crossing, and the check catches each kind
# in a fixture tree of deliberately wrong includes (tests/data/include_boundaries/).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME tools.include_boundaries COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/check_includes.py ${PROJECT_SOURCE_DIR})
set_tests_properties(tools.include_boundaries PROPERTIES LABELS fast)
add_test(NAME tools.include_boundaries_caught COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/check_includes.py
         --expect ${CMAKE_CURRENT_SOURCE_DIR}/data/include_boundaries
         "effects/reaches_in.cpp:2: #include \"passes/dfsph_passes.h\": effects/ must not"
         "colliders/reads_files.cpp:2: #include \"io/stl_loader.h\": colliders/ must not depend on io/"
         "include/sph/leaks.h:5: #include \"core/parallel.h\": a public header"
         "solver/draws.cpp:2: #include \"scene/scene_renderer.h\": not a file of solver/")
set_tests_properties(tools.include_boundaries_caught PROPERTIES LABELS fast)

# GoogleTest suite. Fast tests carry the label "fast"; heavier physics runs carry "heavy" and still run in
# the default `ctest` (the whole suite), but `ctest -L fast` gives the quick loop.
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
  wcsph_test.cpp
)
target_link_libraries(sph_tests PRIVATE sph_solver GTest::gtest GTest::gtest_main)
gtest_discover_tests(sph_tests TEST_FILTER "-*Heavy*" PROPERTIES LABELS fast DISCOVERY_TIMEOUT 60)
gtest_discover_tests(sph_tests TEST_FILTER "*Heavy*" TEST_SUFFIX ".heavy" PROPERTIES LABELS heavy DISCOVERY_TIMEOUT 60)

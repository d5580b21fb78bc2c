# Neighbor search: unit tests (ctest) and the build-cost benchmark (not run by ctest).
add_executable(test_neighbor segment_distance_test.cpp verlet_list_test.cpp)
target_link_libraries(test_neighbor PRIVATE fiberdem_neighbor fiberdem_internal fiberdem_warnings GTest::gtest_main
  OpenMP::OpenMP_CXX)
gtest_discover_tests(test_neighbor)

add_executable(bench_neighbor bench_neighbor.cpp)
target_link_libraries(bench_neighbor PRIVATE fiberdem_neighbor fiberdem_internal fiberdem_warnings
  benchmark::benchmark OpenMP::OpenMP_CXX)

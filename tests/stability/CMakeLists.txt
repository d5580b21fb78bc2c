# Numerical stability at the extremes (issue 8, part 2): GoogleTest cases in
# code-built scenes, each with an explicit expectation, and `fiberdem check`
# warnings through the real executable (check_cli_test.sh).
add_executable(test_stability
  time_step_test.cpp
  contact_work_test.cpp
  materials_test.cpp
  sliding_test.cpp
  overlap_test.cpp)
target_include_directories(test_stability PRIVATE ${PROJECT_SOURCE_DIR}/dem/src)
target_link_libraries(test_stability PRIVATE fiberdem_core GTest::gtest_main fiberdem_warnings)
gtest_discover_tests(test_stability DISCOVERY_TIMEOUT 30)

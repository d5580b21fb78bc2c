# Calibration tests (fiberdem_calibration). Each TEST runs in its own process
# (gtest_discover_tests); the fits take milliseconds.
add_executable(test_calibration
  statistics_test.cpp table_test.cpp kappa_fit_test.cpp damping_fit_test.cpp cli_test.cpp bond_damping_fit_test.cpp)
target_link_libraries(test_calibration PRIVATE fiberdem_calibration fiberdem_warnings
  GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(test_calibration PRIVATE
  FIBERDEM_CALIB_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp"
  FIBERDEM_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # the shipped data files the tests read
gtest_discover_tests(test_calibration DISCOVERY_TIMEOUT 60)

# Fits that run the fiber simulator many times (beta_b from a ring-down, ~10 s).
add_executable(test_calibration_slow bond_damping_fit_slow_test.cpp)
target_link_libraries(test_calibration_slow PRIVATE fiberdem_calibration fiberdem_warnings
  GTest::gtest_main)
gtest_discover_tests(test_calibration_slow DISCOVERY_TIMEOUT 60 PROPERTIES LABELS slow)

# Benchmark (not a test): kappa fit on 1000 points, beta_c fit.
add_executable(bench_calibration bench_calibration.cpp)
target_link_libraries(bench_calibration PRIVATE fiberdem_calibration fiberdem_warnings
  benchmark::benchmark)

# Scene::validate() and the initial-state check on scenes built in code (the
# entry of calibration, verification and benchmarks), issue 18. The command
# line side (exit codes, file:line, untouched output folders) is in
# tests/cli/hardening_test.sh.
add_executable(test_io scene_validate_test.cpp scene_parser_test.cpp)
target_link_libraries(test_io PRIVATE fiberdem_core GTest::gtest_main fiberdem_warnings)
gtest_discover_tests(test_io DISCOVERY_TIMEOUT 30)

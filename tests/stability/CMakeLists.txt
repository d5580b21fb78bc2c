# Numerical stability at the extremes (issue 8, part 2): GoogleTest cases in
# code-built scenes, each with an explicit expectation, and `fiberdem check`
# warnings through the real executable (check_cli_test.sh).
add_executable(test_stability
  time_step_test.cpp
  contact_work_test.cpp
  materials_test.cpp
  sliding_test.cpp
  overlap_test.cpp
  stick_test.cpp
  stick_energy_probe_test.cpp
  check_warnings_test.cpp)
target_link_libraries(test_stability PRIVATE fiberdem_internal)  # white-box: dem/src headers
target_link_libraries(test_stability PRIVATE fiberdem_core GTest::gtest_main fiberdem_warnings)
gtest_discover_tests(test_stability DISCOVERY_TIMEOUT 30)

# The whole Mindlin stick matrix of issue 16 (18 runs of 3 s, 2 of them DISABLED_; ~50 s).
add_executable(test_stick_slow stick_slow_test.cpp)
target_link_libraries(test_stick_slow PRIVATE fiberdem_internal)  # white-box: dem/src headers
target_link_libraries(test_stick_slow PRIVATE fiberdem_core GTest::gtest_main fiberdem_warnings)
gtest_discover_tests(test_stick_slow DISCOVERY_TIMEOUT 30 PROPERTIES LABELS slow TIMEOUT 300)

# `fiberdem check` warnings through the executable (one ctest per case).
foreach(case check_clean check_quality check_warn_dt check_warn_piston check_warn_modulus check_warn_friction)
  add_test(NAME stability_cli_${case}
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_cli_test.sh $<TARGET_FILE:fiberdem>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work_${case} ${case})
  set_tests_properties(stability_cli_${case} PROPERTIES TIMEOUT 60 FAIL_REGULAR_EXPRESSION "FAIL \\[")
endforeach()

# A compression to phi 0.4 from a settled pour (30 fibers, piston at 80 mm/s,
# wall overlaps up to ~0.5 r; ~3 s): blew up at step 28000 while the flat-wall
# blend band had a fixed width (docs/stability.md, "Flat-wall contact stiffness").
add_test(NAME stability_deep_compress_runs
         COMMAND $<TARGET_FILE:fiberdem> run ${CMAKE_CURRENT_SOURCE_DIR}/data/deep_compress.toml
                 --out ${CMAKE_CURRENT_BINARY_DIR}/work_deep_compress --threads 1 --force)
set_tests_properties(stability_deep_compress_runs PROPERTIES TIMEOUT 120
                     PASS_REGULAR_EXPRESSION "SUCCESS: every wall motion program has completed"
                     FAIL_REGULAR_EXPRESSION "FAILURE")

# Engine tests: determinism over thread counts, checkpoints (refusal, kill and
# resume through the real executable), contact history through rebuilds,
# active contacts vs brute force, walls and blow-up handling. The fast set
# runs in a few seconds; the executable runs carry LABELS slow.
add_executable(test_engine
  determinism_test.cpp
  checkpoint_test.cpp
  history_rebuild_test.cpp
  brute_force_contacts_test.cpp
  walls_test.cpp
  blowup_test.cpp
  cylinder_chord_test.cpp
  resume_sweep_test.cpp
  joint_history_test.cpp
  thread_governor_test.cpp
  guard_test.cpp
  initial_velocity_test.cpp
  damping_mesh_test.cpp
  curved_elements_test.cpp)
target_link_libraries(test_engine PRIVATE fiberdem_internal)  # white-box: dem/src headers
target_link_libraries(test_engine PRIVATE fiberdem_core GTest::gtest_main fiberdem_warnings)
gtest_discover_tests(test_engine DISCOVERY_TIMEOUT 30)

# The stacked beds of `fiberdem bench growth_*` (dem/app/stack_bed.cpp, an
# app source compiled in: the stacking is not part of the library).
add_executable(test_stack_bed stack_bed_test.cpp ${PROJECT_SOURCE_DIR}/dem/app/stack_bed.cpp)
target_include_directories(test_stack_bed PRIVATE ${PROJECT_SOURCE_DIR}/dem/app)
target_link_libraries(test_stack_bed PRIVATE fiberdem_core GTest::gtest_main fiberdem_warnings)
gtest_discover_tests(test_stack_bed DISCOVERY_TIMEOUT 30)

add_executable(test_engine_resume resume_test.cpp)
target_link_libraries(test_engine_resume PRIVATE fiberdem_core GTest::gtest_main fiberdem_warnings)
target_compile_definitions(test_engine_resume PRIVATE
  FIBERDEM_EXE="$<TARGET_FILE:fiberdem>"
  ENGINE_TEST_WORK="${CMAKE_CURRENT_BINARY_DIR}/work_resume")
add_dependencies(test_engine_resume fiberdem)
# The cases share one work folder (the uninterrupted reference run): never in parallel.
gtest_discover_tests(test_engine_resume DISCOVERY_TIMEOUT 30 PROPERTIES LABELS slow TIMEOUT 120 RUN_SERIAL TRUE)

# `fiberdem verify` on the engine-level contact cases (all six; `incline` was
# left out until the wall-contact flicker and the history-slot switch were
# fixed on 2026-12-14).
add_test(NAME verify_contact_cases
         COMMAND $<TARGET_FILE:fiberdem> verify head_on_collision wall_impact crossed_squeeze
                 parallel_squeeze oblique_impact incline
                 --out ${CMAKE_CURRENT_BINARY_DIR}/verify_out)
set_tests_properties(verify_contact_cases PROPERTIES LABELS verify TIMEOUT 120)

# `fiberdem verify` on the shipped example data/scenes/examples/head_on.toml
# (fibers launched by initial velocities; restitution vs the 1-DOF ODE).
add_test(NAME verify_head_on_example
         COMMAND $<TARGET_FILE:fiberdem> verify head_on_example
                 --out ${CMAKE_CURRENT_BINARY_DIR}/verify_head_on_out)
set_tests_properties(verify_head_on_example PROPERTIES LABELS verify TIMEOUT 60)

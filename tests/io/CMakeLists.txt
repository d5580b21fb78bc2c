# Scene::validate() and the initial-state check on scenes built in code (the
# entry of calibration, verification and benchmarks), issue 18. The command
# line side (exit codes, file:line, untouched output folders) is in
# tests/cli/hardening_test.sh.
add_executable(test_io scene_validate_test.cpp scene_parser_test.cpp shipped_scenes_test.cpp)
target_link_libraries(test_io PRIVATE fiberdem_core GTest::gtest_main fiberdem_warnings fiberdem_tomlpp)
target_compile_definitions(test_io PRIVATE FIBERDEM_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_io DISCOVERY_TIMEOUT 30)

# The VTK output read back by an independent reader (tests/io/vtk_check.py,
# Python stdlib only): counts, connectivity, the no-duplicate last snapshot,
# forces against a hand-computed weight and against contact_forces.csv, in
# ASCII and raw appended binary (docs/verification.md, "VTK output").
find_program(FIBERDEM_SYS_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(FIBERDEM_SYS_PYTHON3)
  foreach(c IN ITEMS "floor;ascii" "floor;binary" "bridge;binary" "bridge;ascii")
    list(GET c 0 scene)
    list(GET c 1 format)
    add_test(NAME vtk_${scene}_${format}
             COMMAND ${FIBERDEM_SYS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/vtk_check.py $<TARGET_FILE:fiberdem>
                     ${CMAKE_CURRENT_BINARY_DIR}/work_vtk ${scene} ${format})
    set_tests_properties(vtk_${scene}_${format} PROPERTIES TIMEOUT 120 FAIL_REGULAR_EXPRESSION "FAIL ")
  endforeach()
endif()

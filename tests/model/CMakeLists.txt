# Tests of the bonded-fiber model (paper Section 2), the integrator, the
# cantilever verification (the scene parser is in tests/io). The whole set runs in a few
# seconds; anything slower would go in a separate executable labelled `slow`.
set(FIBERDEM_MODEL_TESTS
  bond_stiffness_test.cpp
  bond_objectivity_test.cpp
  bond_lanes_test.cpp
  energy_damping_test.cpp
  stability_test.cpp
  lumping_test.cpp
  elastica_test.cpp
  cantilever_test.cpp
  resample_test.cpp
  shear_area_test.cpp
)
add_executable(test_model ${FIBERDEM_MODEL_TESTS})
target_link_libraries(test_model PRIVATE fiberdem_internal)  # white-box: dem/src headers
target_link_libraries(test_model PRIVATE fiberdem_verify fiberdem_core GTest::gtest_main fiberdem_warnings)
gtest_discover_tests(test_model DISCOVERY_TIMEOUT 30)

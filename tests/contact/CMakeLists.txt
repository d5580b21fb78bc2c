# Contact library tests (fast) and the contact kernel benchmark (not a test).
file(GLOB FIBERDEM_CONTACT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(test_contact ${FIBERDEM_CONTACT_TESTS})
target_link_libraries(test_contact PRIVATE fiberdem_contact fiberdem_internal GTest::gtest_main fiberdem_warnings)
gtest_discover_tests(test_contact DISCOVERY_TIMEOUT 30)

add_executable(bench_contact bench_contact.cpp)
target_link_libraries(bench_contact PRIVATE fiberdem_contact fiberdem_internal benchmark::benchmark
                      fiberdem_warnings)

# Each area keeps its tests in its own folder with its own CMakeLists.txt.
# Tests see dem/include (through fiberdem_core or one area library); the
# white-box tests that need internal headers (dem/src/...) link the documented
# target fiberdem_internal (dem/CMakeLists.txt): test_contact, bench_contact,
# test_neighbor, bench_neighbor (the contact and neighbor internals), test_model
# (model/bond_lanes.hpp, verify/cantilever.hpp), test_engine, test_stability,
# test_stick_slow (engine/contact_engine.hpp and the stages).
# tests/support: the helpers shared by the test folders (tolerances.hpp: the
# recurring round-off levels; scene_builder.hpp: Scenes built in code).
include_directories(${CMAKE_CURRENT_SOURCE_DIR}/support)
foreach(area model contact neighbor engine calibration fem cli stability install io layers)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    if(area STREQUAL "calibration" AND NOT FIBERDEM_BUILD_CALIBRATION)
      continue()
    endif()
    if(area STREQUAL "fem" AND NOT FIBERDEM_BUILD_FEM)
      continue()
    endif()
    add_subdirectory(${area})
  endif()
endforeach()

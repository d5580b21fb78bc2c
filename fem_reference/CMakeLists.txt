# deal.II FEM reference programs (issue "FEM reference"). Built as a separate
# executable, fiberdem-fem, so no DEM binary pays deal.II's start-up cost.
# Toolchain notes: link with lld (global), make our own INTERFACE target from
# the deal.II config instead of DEAL_II_SETUP_TARGET (which leaks -O2 -g).
find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR})
include(${DEAL_II_TARGET_CONFIG})

add_library(fiberdem_dealii INTERFACE)
target_include_directories(fiberdem_dealii SYSTEM INTERFACE ${DEAL_II_INCLUDE_DIRS})
target_compile_definitions(fiberdem_dealii INTERFACE ${DEAL_II_USER_DEFINITIONS}
  $<$<CONFIG:Debug>:${DEAL_II_USER_DEFINITIONS_DEBUG}>)
target_link_libraries(fiberdem_dealii INTERFACE $<IF:$<CONFIG:Debug>,deal.ii.g,deal.ii>)

# The problems live in a library so that tests/fem can run them in-process
# (one deal.II start-up per test binary). Headers in include/ carry no deal.II.
add_library(fiberdem_fem STATIC
  src/cantilever.cpp
  src/crossed_cylinders.cpp
  src/crossed_cylinders_geometry.cpp
  src/crossed_cylinders_mpi.cpp
  src/parallel_cylinders.cpp
  src/multi_contact_beam.cpp
  src/multi_contact_beam_parameters.cpp
  src/report.cpp)
target_include_directories(fiberdem_fem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${PROJECT_SOURCE_DIR}/dem/include)  # header-only elastica reference
target_link_libraries(fiberdem_fem PUBLIC fiberdem_dealii
  PRIVATE fiberdem_warnings)

add_executable(fiberdem-fem src/main.cpp)
target_link_libraries(fiberdem-fem PRIVATE fiberdem_fem CLI11::CLI11 fiberdem_warnings)

# Parameter files next to the binary so `fiberdem fem ...` finds its defaults.
foreach(prm cantilever.prm cantilever_2d.prm crossed_cylinders.prm parallel_cylinders.prm
        multi_contact_beam.prm)
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/${prm} ${CMAKE_BINARY_DIR}/bin/${prm} COPYONLY)
endforeach()

# Utilities::MPI::all_gather packs through boost::iostreams' gzip filter,
# where GCC 12 reports a false -Wrestrict (a memcpy of "2^63 bytes") once it
# is inlined into this file.
set_source_files_properties(src/crossed_cylinders_mpi.cpp PROPERTIES COMPILE_OPTIONS -Wno-restrict)

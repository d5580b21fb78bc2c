file(GLOB_RECURSE FIBERDEM_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(fiberdem ${FIBERDEM_APP_SOURCES})
target_link_libraries(fiberdem PRIVATE fiberdem_verify fiberdem_core fiberdem_warnings CLI11::CLI11
  nlohmann_json::nlohmann_json)
if(FIBERDEM_BUILD_CALIBRATION)
  target_link_libraries(fiberdem PRIVATE fiberdem_calibration)
  target_compile_definitions(fiberdem PRIVATE FIBERDEM_HAVE_CALIBRATION=1)
endif()
# The sweep's parts (dem/app/sweep/) include each other as "sweep/....hpp".
target_include_directories(fiberdem PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# The sweep-file reader (dem/app/sweep/) uses the scene parser's TOML helper
# (fiberdem/io/toml_reader.hpp, public; toml++ comes with fiberdem_io). The
# app sees dem/include only, never dem/src.
# Distributed sweeps (sweep/mpi_*.cpp; docs/sweep.md). Only sweep/mpi_session.cpp
# includes mpi.h; without MPI it reports that the build has none.
if(FIBERDEM_WITH_MPI AND MPI_CXX_FOUND)
  target_link_libraries(fiberdem PRIVATE MPI::MPI_CXX)
  target_compile_definitions(fiberdem PRIVATE FIBERDEM_HAVE_MPI=1)
endif()

cmake_minimum_required(VERSION 3.25)
project(fiberdem VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(FIBERDEM_BUILD_FEM "Build the deal.II FEM reference (fem_reference/)" ON)
option(FIBERDEM_BUILD_CALIBRATION "Build the Ceres calibration (calibration/)" ON)
option(FIBERDEM_BUILD_TESTS "Build the tests" ON)
option(FIBERDEM_BUILD_PYTHON "Build the Python module (dem/python, needs pybind11-dev)" ON)
# `mpirun -np N fiberdem sweep` (docs/sweep.md): the MPI that deal.II pulls in
# (Debian's OpenMPI). Optional: without it the sweep runs in one process only.
option(FIBERDEM_WITH_MPI "Distributed sweeps over MPI ranks when an MPI is found" ON)

include(cmake/Toolchain.cmake)
include(cmake/Warnings.cmake)
include(cmake/Dependencies.cmake)
if(FIBERDEM_WITH_MPI)
  # The C API from C++ (no deprecated C++ bindings).
  set(MPI_CXX_SKIP_MPICXX ON)
  find_package(MPI COMPONENTS CXX)
  if(NOT MPI_CXX_FOUND)
    message(STATUS "fiberdem: no MPI found; fiberdem sweep runs in one process only")
  endif()
endif()

enable_testing()
add_subdirectory(dem)
if(FIBERDEM_BUILD_CALIBRATION)
  add_subdirectory(calibration)
endif()
if(FIBERDEM_BUILD_FEM)
  add_subdirectory(fem_reference)
endif()
add_subdirectory(dem/app)
if(FIBERDEM_BUILD_PYTHON AND FIBERDEM_BUILD_CALIBRATION)
  add_subdirectory(dem/python)
endif()

# `cmake --install build --prefix DIR`: a relocatable tree. The executables
# find the shipped files in DIR/share/fiberdem from their own location
# (fiberdem/resources.hpp); nothing refers to the source tree.
install(TARGETS fiberdem RUNTIME DESTINATION bin)
if(FIBERDEM_BUILD_CALIBRATION)
  install(TARGETS fiberdem-calibrate RUNTIME DESTINATION bin)
endif()
install(PROGRAMS scripts/demo DESTINATION bin RENAME fiberdem-demo)
install(DIRECTORY data/ DESTINATION share/fiberdem/data)
install(FILES scripts/plot_cantilever.py scripts/plot_compression.py scripts/plot_sweep.py
              scripts/plot_tradeoff.py DESTINATION share/fiberdem/scripts)
install(DIRECTORY calibration/scripts/ DESTINATION share/fiberdem/calibration/scripts)
if(FIBERDEM_BUILD_TESTS)
  add_subdirectory(tests)
endif()

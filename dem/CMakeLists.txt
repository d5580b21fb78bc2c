# The DEM library: one static library per folder of dem/src, each linking
# only the folders below it (docs/architecture.md, "Libraries"):
#
#   fiberdem_verify    dem/src/verify/    verification cases (`fiberdem verify`)
#   fiberdem_observe   dem/src/observe/   observers and the run driver (run_scene)
#   fiberdem_io        dem/src/io/        scene files, checkpoints
#   fiberdem_output    dem/src/output/    time series, nodes.csv, VTK, shipped-file lookup
#   fiberdem_engine    dem/src/engine/    Simulation and the stages of a step
#   fiberdem_prescribe dem/src/prescribe/ wall motion programs
#   fiberdem_model     dem/src/model/     scene, bonds, lumping, packing, stability
#   fiberdem_contact   dem/src/contact/   geometry, classification, contact laws
#   fiberdem_neighbor  dem/src/neighbor/  cell grid + Verlet candidate lists
#   fiberdem_version   dem/src/version.cpp
#
# The include rule (an include only names its own folder or one below it) is
# checked by the ctest `library_layers` (scripts/check_layers.py).
#
# fiberdem_core is the API for the apps, calibration/ and dem/python: every
# library but the verification cases, with dem/include on the include path
# and not dem/src. Tests that need internal headers link fiberdem_internal
# (adds dem/src to their include path); nothing else may.
function(fiberdem_folder_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} Eigen3::Eigen OpenMP::OpenMP_CXX
                                PRIVATE fiberdem_warnings)
  # PIC: the Python module (dem/python) links these into a shared object.
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# The sources of one folder (one concept per header/source pair).
function(fiberdem_folder_sources out dir)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${dir}/*.cpp)
  set(${out} ${srcs} PARENT_SCOPE)
endfunction()

foreach(folder contact neighbor model prescribe engine output io observe verify)
  fiberdem_folder_sources(FIBERDEM_${folder}_SOURCES ${folder})
endforeach()

# Provenance of the binary (git commit, build type; fiberdem/version.hpp),
# regenerated at every build (cmake/BuildInfo.cmake).
set(FIBERDEM_BUILD_INFO ${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.cpp)
add_custom_target(fiberdem_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${FIBERDEM_BUILD_INFO}
          -DBUILD_TYPE=${CMAKE_BUILD_TYPE} -P ${PROJECT_SOURCE_DIR}/cmake/BuildInfo.cmake
  BYPRODUCTS ${FIBERDEM_BUILD_INFO}
  COMMENT "fiberdem build info (git commit)" VERBATIM)
fiberdem_folder_library(fiberdem_version SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/version.cpp
  ${FIBERDEM_BUILD_INFO})
add_dependencies(fiberdem_version fiberdem_build_info)
fiberdem_folder_library(fiberdem_contact SOURCES ${FIBERDEM_contact_SOURCES})
fiberdem_folder_library(fiberdem_neighbor SOURCES ${FIBERDEM_neighbor_SOURCES})
fiberdem_folder_library(fiberdem_model SOURCES ${FIBERDEM_model_SOURCES}
  DEPS fiberdem_contact fiberdem_neighbor)
fiberdem_folder_library(fiberdem_prescribe SOURCES ${FIBERDEM_prescribe_SOURCES}
  DEPS fiberdem_model)
fiberdem_folder_library(fiberdem_engine SOURCES ${FIBERDEM_engine_SOURCES}
  DEPS fiberdem_prescribe fiberdem_neighbor fiberdem_contact fiberdem_model)
fiberdem_folder_library(fiberdem_output SOURCES ${FIBERDEM_output_SOURCES}
  DEPS fiberdem_engine)
# No source-tree path is compiled in: the shipped files are found from the
# executable (fiberdem/resources.hpp).
target_compile_definitions(fiberdem_output PUBLIC FIBERDEM_PYTHON="${FIBERDEM_PYTHON}")
fiberdem_folder_library(fiberdem_io SOURCES ${FIBERDEM_io_SOURCES}
  DEPS fiberdem_output fiberdem_engine fiberdem_model fiberdem_version)
# fiberdem/io/toml_reader.hpp (used by the sweep files of dem/app) includes toml++.
target_link_libraries(fiberdem_io PUBLIC fiberdem_tomlpp)
fiberdem_folder_library(fiberdem_observe SOURCES ${FIBERDEM_observe_SOURCES}
  DEPS fiberdem_io fiberdem_output fiberdem_engine)
target_link_libraries(fiberdem_observe PRIVATE nlohmann_json::nlohmann_json)
fiberdem_folder_library(fiberdem_verify SOURCES ${FIBERDEM_verify_SOURCES}
  DEPS fiberdem_observe fiberdem_io fiberdem_engine)

add_library(fiberdem_core INTERFACE)
target_link_libraries(fiberdem_core INTERFACE fiberdem_observe fiberdem_io fiberdem_output
  fiberdem_engine fiberdem_prescribe fiberdem_model fiberdem_contact fiberdem_neighbor
  fiberdem_version)

# Internal headers (dem/src) for white-box tests only: tests/CMakeLists.txt
# lists which test executables use it.
add_library(fiberdem_internal INTERFACE)
target_include_directories(fiberdem_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)

# The build tree's resource folder (build/share/fiberdem), laid out as an
# installed tree's, linking to the source tree.
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share/fiberdem/calibration)
foreach(res data scripts calibration/scripts)
  if(NOT EXISTS ${PROJECT_BINARY_DIR}/share/fiberdem/${res})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${res} ${PROJECT_BINARY_DIR}/share/fiberdem/${res} SYMBOLIC)
  endif()
endforeach()

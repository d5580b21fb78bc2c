# The DEM library, split by area so each can be built and tested on its own:
#   fiberdem_contact   dem/src/contact/   geometry, classification, contact laws
#   fiberdem_neighbor  dem/src/neighbor/  cell grid + Verlet candidate lists
#   fiberdem_core      everything else in dem/src/ (model, engine, io, verify)
# Sources are picked up by glob (one concept per header/source pair).
function(fiberdem_area_library name dir)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${dir}/*.cpp)
  if(NOT srcs)
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(${name} INTERFACE Eigen3::Eigen)
    return()
  endif()
  add_library(${name} STATIC ${srcs})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(${name} PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE fiberdem_warnings)
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

fiberdem_area_library(fiberdem_contact contact)
fiberdem_area_library(fiberdem_neighbor neighbor)

file(GLOB_RECURSE FIBERDEM_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM FIBERDEM_CORE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/version.cpp)
list(FILTER FIBERDEM_CORE_SOURCES EXCLUDE REGEX "/src/(contact|neighbor)/")
# Provenance of the binary (git commit, build type; fiberdem/version.hpp),
# regenerated at every build (cmake/BuildInfo.cmake).
set(FIBERDEM_BUILD_INFO ${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.cpp)
add_custom_target(fiberdem_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${FIBERDEM_BUILD_INFO}
          -DBUILD_TYPE=${CMAKE_BUILD_TYPE} -P ${PROJECT_SOURCE_DIR}/cmake/BuildInfo.cmake
  BYPRODUCTS ${FIBERDEM_BUILD_INFO}
  COMMENT "fiberdem build info (git commit)" VERBATIM)
add_library(fiberdem_core STATIC ${FIBERDEM_CORE_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/src/version.cpp
            ${FIBERDEM_BUILD_INFO})
add_dependencies(fiberdem_core fiberdem_build_info)
target_include_directories(fiberdem_core
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(fiberdem_core
  PUBLIC fiberdem_contact fiberdem_neighbor Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE fiberdem_warnings fiberdem_tomlpp nlohmann_json::nlohmann_json)
# No source-tree path is compiled in: the shipped files are found from the
# executable (fiberdem/resources.hpp).
target_compile_definitions(fiberdem_core PUBLIC FIBERDEM_PYTHON="${FIBERDEM_PYTHON}")

# The build tree's resource folder (build/share/fiberdem), laid out as an
# installed tree's, linking to the source tree.
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share/fiberdem/calibration)
foreach(res data scripts calibration/scripts)
  if(NOT EXISTS ${PROJECT_BINARY_DIR}/share/fiberdem/${res})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${res} ${PROJECT_BINARY_DIR}/share/fiberdem/${res} SYMBOLIC)
  endif()
endforeach()
set_target_properties(fiberdem_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

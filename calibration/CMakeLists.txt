# fiberdem_calibration: Ceres-based parameter fits (issue "Calibration").
file(GLOB_RECURSE FIBERDEM_CALIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(fiberdem_calibration STATIC ${FIBERDEM_CALIB_SOURCES})
# PIC: the Python module (dem/python) links it into a shared object.
set_target_properties(fiberdem_calibration PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(fiberdem_calibration PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fiberdem_calibration PUBLIC fiberdem_core Ceres::ceres
  PRIVATE fiberdem_warnings nlohmann_json::nlohmann_json CLI11::CLI11)

# Standalone front end (same as `fiberdem calibrate ...`).
add_executable(fiberdem-calibrate ${CMAKE_CURRENT_SOURCE_DIR}/app/fiberdem_calibrate.cpp)
target_link_libraries(fiberdem-calibrate PRIVATE fiberdem_calibration fiberdem_warnings)

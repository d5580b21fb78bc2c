find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(CLI11 2 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# toml++ header-only (a bare include); do not mix with the shared library.
find_path(FIBERDEM_TOMLPP_INCLUDE toml++/toml.h REQUIRED)
add_library(fiberdem_tomlpp INTERFACE)
target_include_directories(fiberdem_tomlpp SYSTEM INTERFACE ${FIBERDEM_TOMLPP_INCLUDE})
target_compile_definitions(fiberdem_tomlpp INTERFACE TOML_HEADER_ONLY=1 TOML_EXCEPTIONS=1)

if(FIBERDEM_BUILD_CALIBRATION)
  find_package(Ceres 2.1 REQUIRED)
endif()
if(FIBERDEM_BUILD_TESTS)
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
  include(GoogleTest)
endif()

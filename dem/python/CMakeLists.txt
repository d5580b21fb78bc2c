# The Python module (issue 20, docs/python.md): `_fiberdem` (pybind11, C++)
# plus the pure-Python package `fiberdem` around it, assembled in
# build/python/fiberdem so that `PYTHONPATH=build/python` (or scripts/python)
# imports it from the build tree. Built against Debian's /usr/bin/python3.
set(PYBIND11_FINDPYTHON ON)
set(Python_EXECUTABLE ${FIBERDEM_PYTHON})
find_package(pybind11 CONFIG REQUIRED)

set(FIBERDEM_PY_DIR ${CMAKE_BINARY_DIR}/python/fiberdem)
# NO_EXTRAS: no -flto (GCC LTO objects do not link with lld, docs/toolchain)
pybind11_add_module(_fiberdem MODULE NO_EXTRAS src/module.cpp src/simulation.cpp src/contacts.cpp
                    src/calibrate.cpp)
target_link_libraries(_fiberdem PRIVATE fiberdem_core fiberdem_calibration)
set_target_properties(_fiberdem PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${FIBERDEM_PY_DIR})
target_compile_options(_fiberdem PRIVATE -Wall -Wextra)
set_target_properties(_fiberdem PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# The pure-Python files, copied next to the extension at build time.
file(GLOB FIBERDEM_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fiberdem/*.py)
set(FIBERDEM_PY_COPIES)
foreach(src ${FIBERDEM_PY_SOURCES})
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${FIBERDEM_PY_DIR}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${FIBERDEM_PY_DIR}/${name}
                     DEPENDS ${src})
  list(APPEND FIBERDEM_PY_COPIES ${FIBERDEM_PY_DIR}/${name})
endforeach()
add_custom_target(fiberdem_python ALL DEPENDS ${FIBERDEM_PY_COPIES} _fiberdem)

# cmake --install: the package in `DIR/python/fiberdem` (PYTHONPATH=DIR/python)
# and `DIR/bin/fiberdem-python`, the interpreter with that path set (the
# installed counterpart of scripts/python; tests/install checks both).
install(TARGETS _fiberdem LIBRARY DESTINATION python/fiberdem)
install(FILES ${FIBERDEM_PY_SOURCES} DESTINATION python/fiberdem)
configure_file(fiberdem-python.in ${CMAKE_CURRENT_BINARY_DIR}/fiberdem-python @ONLY)
install(PROGRAMS ${CMAKE_CURRENT_BINARY_DIR}/fiberdem-python DESTINATION bin)

if(FIBERDEM_BUILD_TESTS)
  # pytest under ctest (label python): the module from the build tree, the
  # examples on small cases, the fiberdem executable for the CLI comparisons.
  add_test(NAME python_tests
           COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_BINARY_DIR}/python
                   FIBERDEM_EXE=$<TARGET_FILE:fiberdem> FIBERDEM_SOURCE=${PROJECT_SOURCE_DIR}
                   ${FIBERDEM_PYTHON} -m pytest -q -p no:cacheprovider
                   --basetemp=${CMAKE_CURRENT_BINARY_DIR}/pytest_tmp ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES LABELS python TIMEOUT 600)
endif()

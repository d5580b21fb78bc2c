# The library graph of dem/src (docs/architecture.md, "Libraries"): every
# #include names a header of its own folder or of one below it, and the apps,
# calibration and dem/python include public headers only.
add_test(NAME library_layers
         COMMAND ${FIBERDEM_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/check_layers.py ${PROJECT_SOURCE_DIR})
# The check can fail: a fixture tree with an upward include (model -> engine)
# and an app including dem/src must give exactly those two violations.
add_test(NAME library_layers_refuses_upward
         COMMAND ${FIBERDEM_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/check_layers.py
                 ${CMAKE_CURRENT_SOURCE_DIR}/upward)
set_tests_properties(library_layers_refuses_upward PROPERTIES
  PASS_REGULAR_EXPRESSION "upward.cpp:3: \"engine/contact_engine.hpp\" \\(engine\\) is not below model.*internal.cpp:3: \"model/upward.cpp\" is internal.*2 violation")
set_tests_properties(library_layers library_layers_refuses_upward PROPERTIES LABELS fast TIMEOUT 30)

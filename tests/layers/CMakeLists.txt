# Checks of the source tree, each with a fixture tree it must refuse (so
# that it can fail):
#   - library_layers: the library graph of dem/src (docs/architecture.md,
#     "Libraries"): every #include names a header of its own folder or of one
#     below it, and the apps, calibration and dem/python include public
#     headers only (scripts/check_layers.py). The fixture has an upward
#     include (model -> engine) and an app including dem/src: exactly those
#     two violations.
#   - function_length: no function of dem/ or calibration/ over 150 lines
#     (issue 19 item 4; scripts/check_function_length.py). The fixture's
#     151-line function is reported, its 150-line one is not.
function(fiberdem_source_check name script fixture refusal)
  add_test(NAME ${name}
           COMMAND ${FIBERDEM_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/${script} ${PROJECT_SOURCE_DIR})
  add_test(NAME ${name}_refuses_${fixture}
           COMMAND ${FIBERDEM_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/${script}
                   ${CMAKE_CURRENT_SOURCE_DIR}/${fixture})
  set_tests_properties(${name}_refuses_${fixture} PROPERTIES PASS_REGULAR_EXPRESSION "${refusal}")
  set_tests_properties(${name} ${name}_refuses_${fixture} PROPERTIES LABELS fast TIMEOUT 30)
endfunction()

fiberdem_source_check(library_layers check_layers.py upward
  "upward.cpp:3: \"engine/contact_engine.hpp\" \\(engine\\) is not below model.*internal.cpp:3: \"model/upward.cpp\" is internal.*2 violation")
fiberdem_source_check(function_length check_function_length.py long_function
  "long.cpp:12-162: too_long is 151 lines \\(at most 150\\)\ncheck_function_length: 1 function")

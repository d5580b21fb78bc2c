# The installed tree is relocatable (issue 19, item 5): install into a
# temporary prefix, move it, and run the moved fiberdem on a verification
# case that reads the shipped data (data/scenes/examples/head_on.toml) and
# the moved demo on a few steps; the executables must not contain the source
# tree's path.
add_test(NAME install_relocatable
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/relocatable_install.sh ${PROJECT_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/work ${PROJECT_SOURCE_DIR})
set_tests_properties(install_relocatable PROPERTIES LABELS install TIMEOUT 180)

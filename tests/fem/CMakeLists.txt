# deal.II reference tests: ONE test binary (each process pays ~0.8 s of
# deal.II start-up), coarse meshes, all labelled fem.
add_executable(test_fem fem_reference_test.cpp multi_contact_beam_test.cpp)
target_link_libraries(test_fem PRIVATE fiberdem_fem GTest::gtest_main fiberdem_warnings)
gtest_discover_tests(test_fem PROPERTIES LABELS fem DISCOVERY_TIMEOUT 60)

# Bad .prm files are refused with exit code 2 (fiberdem-fem itself).
foreach(bad unknown_entry negative_modulus)
  add_test(NAME fem_cli_refuses_${bad}
    COMMAND sh -c "$<TARGET_FILE:fiberdem-fem> cantilever --prm ${CMAKE_CURRENT_SOURCE_DIR}/bad_${bad}.prm --out ${CMAKE_CURRENT_BINARY_DIR}/bad; test $? -eq 2")
  set_tests_properties(fem_cli_refuses_${bad} PROPERTIES LABELS fem)
endforeach()
# 2D plane stress with neo-Hookean: exit code 2 and the message names the entry.
add_test(NAME fem_cli_refuses_plane_stress_neo_hookean
  COMMAND sh -c "$<TARGET_FILE:fiberdem-fem> cantilever --prm ${CMAKE_CURRENT_SOURCE_DIR}/bad_plane_stress_neo_hookean.prm --out ${CMAKE_CURRENT_BINARY_DIR}/bad 2> ${CMAKE_CURRENT_BINARY_DIR}/bad_plane_stress.err; test $? -eq 2 && grep -q 'Geometry/Section' ${CMAKE_CURRENT_BINARY_DIR}/bad_plane_stress.err")
set_tests_properties(fem_cli_refuses_plane_stress_neo_hookean PROPERTIES LABELS fem)
# Parallel cylinders: a decreasing overlap list is refused, naming the entry.
add_test(NAME fem_cli_refuses_parallel_bad_overlaps
  COMMAND sh -c "$<TARGET_FILE:fiberdem-fem> parallel-cylinders --prm ${CMAKE_CURRENT_SOURCE_DIR}/bad_parallel_overlaps.prm --out ${CMAKE_CURRENT_BINARY_DIR}/bad 2> ${CMAKE_CURRENT_BINARY_DIR}/bad_parallel.err; test $? -eq 2 && grep -q 'Load/Overlaps' ${CMAKE_CURRENT_BINARY_DIR}/bad_parallel.err")
set_tests_properties(fem_cli_refuses_parallel_bad_overlaps PROPERTIES LABELS fem)
# Multi-contact beam: a travel beyond the small-strain range is refused, naming the entry.
add_test(NAME fem_cli_refuses_multi_contact_bad_travels
  COMMAND sh -c "$<TARGET_FILE:fiberdem-fem> multi-contact-beam --prm ${CMAKE_CURRENT_SOURCE_DIR}/bad_multi_contact_travels.prm --out ${CMAKE_CURRENT_BINARY_DIR}/bad 2> ${CMAKE_CURRENT_BINARY_DIR}/bad_multi_contact.err; test $? -eq 2 && grep -q 'Load/Travels' ${CMAKE_CURRENT_BINARY_DIR}/bad_multi_contact.err && ! test -e ${CMAKE_CURRENT_BINARY_DIR}/bad/multi_contact_beam_lambda6_refine0.csv")
set_tests_properties(fem_cli_refuses_multi_contact_bad_travels PROPERTIES LABELS fem)
# DEM three-rod bending against the shipped multi-contact CSVs (no deal.II in
# this process; ~3 s): fails when a CSV is missing, a run does not settle, or
# the converged rows leave their tolerance (docs/verification.md).
add_test(NAME verify_fem_multi_contact
  COMMAND $<TARGET_FILE:fiberdem> verify fem_multi_contact --out ${CMAKE_CURRENT_BINARY_DIR}/verify_multi_contact)
set_tests_properties(verify_fem_multi_contact PROPERTIES LABELS "fem;verify" TIMEOUT 120)
# Curved elements (issue 17 item 3): the same three-rod test, every mesh checked.
add_test(NAME verify_fem_multi_contact_curved
  COMMAND $<TARGET_FILE:fiberdem> verify fem_multi_contact_curved --out ${CMAKE_CURRENT_BINARY_DIR}/verify_multi_contact_curved)
set_tests_properties(verify_fem_multi_contact_curved PROPERTIES LABELS "fem;verify" TIMEOUT 180)
# The same with the FEM section's shear area (materials.shear_coefficient): one continuum on both sides.
add_test(NAME verify_fem_multi_contact_matched
  COMMAND $<TARGET_FILE:fiberdem> verify fem_multi_contact_matched --out ${CMAKE_CURRENT_BINARY_DIR}/verify_multi_contact_matched)
set_tests_properties(verify_fem_multi_contact_matched PROPERTIES LABELS "fem;verify" TIMEOUT 120)

# The distributed crossed-cylinder solver (issue 21) under mpirun, label mpi.
# Root in CI: OpenMPI refuses to run as root unless told by these variables.
# Cheap: refine-0 / 3-level meshes, three overlaps, ~10-30 s each on 2 cores.
find_program(FIBERDEM_MPIEXEC NAMES mpiexec mpirun)
find_program(FIBERDEM_SYS_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(FIBERDEM_MPIEXEC AND FIBERDEM_SYS_PYTHON)
  set(mpi_driver ${FIBERDEM_SYS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/mpi_crossed_cylinders.py
      --fem $<TARGET_FILE:fiberdem-fem> --mpiexec ${FIBERDEM_MPIEXEC})
  # B rigid: the same LCP as the dense solver (M = G), so the same numbers to
  # the CG tolerance (measured 2e-11); 1e-6 is the issue's agreement target.
  # Also the distributed solver without mpirun (one rank) against 2 ranks.
  add_test(NAME fem_mpi_rigid_90deg_matches_dense
    COMMAND ${mpi_driver} --prm ${CMAKE_CURRENT_SOURCE_DIR}/mpi_coarse_90deg_rigid.prm
            --out ${CMAKE_CURRENT_BINARY_DIR}/mpi_rigid_90 --rtol 1e-6 --one-rank)
  # The half model (60 deg, no symmetry planes), B rigid: same LCP, 1e-6.
  add_test(NAME fem_mpi_rigid_60deg_matches_dense
    COMMAND ${mpi_driver} --prm ${CMAKE_CURRENT_SOURCE_DIR}/mpi_coarse_60deg_rigid.prm
            --out ${CMAKE_CURRENT_BINARY_DIR}/mpi_rigid_60 --rtol 1e-6)
  # Both deforming: gap rows on one side of the bisector (consistent
  # formulation) against the dense sym((I+W)G) LCP on the refine-0 mesh:
  # measured -0.15 % / -0.96 % / -0.90 %; 2 % is the difference of two
  # discretizations of the image coupling at this mesh (docs/verification.md).
  add_test(NAME fem_mpi_deformable_90deg_near_dense
    COMMAND ${mpi_driver} --prm ${CMAKE_CURRENT_SOURCE_DIR}/mpi_coarse_90deg.prm
            --out ${CMAKE_CURRENT_BINARY_DIR}/mpi_def_90 --rtol 0.02)
  set_tests_properties(fem_mpi_rigid_90deg_matches_dense fem_mpi_rigid_60deg_matches_dense
    fem_mpi_deformable_90deg_near_dense PROPERTIES LABELS "mpi;fem" TIMEOUT 300 PROCESSORS 2
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
endif()

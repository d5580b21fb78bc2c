# Command-line tests: run the built `fiberdem` executable on good and bad
# scenes through tests/cli/cli_test.sh (one ctest per case, each in its own
# work directory under the build tree).
set(FIBERDEM_CLI_CASES
  bad_scene
  bad_initial_velocity
  syntax_error
  unknown_key
  unstable_dt
  missing_scene
  existing_output
  check_ratio
  verify_unknown
  run_cantilever)
foreach(case IN LISTS FIBERDEM_CLI_CASES)
  add_test(NAME cli_${case}
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:fiberdem>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work_${case} ${case})
  set_tests_properties(cli_${case} PROPERTIES TIMEOUT 60 FAIL_REGULAR_EXPRESSION "FAIL \\[")
endforeach()
# fiberdem sweep (tests/cli/sweep_test.sh): a tiny poured-and-pressed study.
foreach(case IN ITEMS run_skip_fail_table resume lock bad_file tradeoff tradeoff_bad)
  add_test(NAME cli_sweep_${case}
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.sh $<TARGET_FILE:fiberdem>
                   ${CMAKE_CURRENT_BINARY_DIR}/work_sweep_${case} ${case})
  set_tests_properties(cli_sweep_${case} PROPERTIES TIMEOUT 60 FAIL_REGULAR_EXPRESSION "FAIL \\[")
endforeach()
# `mpirun -np N fiberdem sweep` (issue 21; docs/sweep.md "Many hosts: MPI"),
# label mpi: oversubscribed, root-safe through the OMPI variables as in tests/fem.
if(FIBERDEM_WITH_MPI AND MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
  foreach(case IN ITEMS mpi_matches_single mpi_kill_rank mpi_lost_rank_recovery)
    add_test(NAME cli_sweep_${case}
             COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.sh $<TARGET_FILE:fiberdem>
                     ${CMAKE_CURRENT_BINARY_DIR}/work_sweep_${case} ${case})
    set_tests_properties(cli_sweep_${case} PROPERTIES LABELS "mpi" TIMEOUT 240 PROCESSORS 2
      FAIL_REGULAR_EXPRESSION "FAIL \\["
      ENVIRONMENT "FIBERDEM_MPIEXEC=${MPIEXEC_EXECUTABLE};OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
  endforeach()
endif()
# Bad inputs by category (issue 18, tests/cli/hardening_test.sh): exit 2, the
# message with file:line and key, untouched output folders.
foreach(case IN ITEMS finite integers steps files sizes initial library commands)
  add_test(NAME cli_hardening_${case}
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/hardening_test.sh $<TARGET_FILE:fiberdem>
                   ${CMAKE_CURRENT_BINARY_DIR}/work_hardening_${case} ${case})
  set_tests_properties(cli_hardening_${case} PROPERTIES TIMEOUT 60 FAIL_REGULAR_EXPRESSION "FAIL \\[")
endforeach()
# The shipped pour -> compress sequences with default output folders, from
# an unrelated working directory and from the repo root (tests/cli/scenes_test.sh).
foreach(case IN ITEMS order_elsewhere order_root missing_pour bad_keys)
  add_test(NAME cli_scenes_${case}
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/scenes_test.sh $<TARGET_FILE:fiberdem>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work_scenes_${case} ${case})
  set_tests_properties(cli_scenes_${case} PROPERTIES TIMEOUT 120 FAIL_REGULAR_EXPRESSION "FAIL \\[")
endforeach()
# Resume that cannot be fooled (issue 18, tests/cli/resume_test.sh): byte-
# identical outputs after a stop, SIGKILL or a failed write, refusals that
# leave the folder untouched, one writer per folder, provenance.
foreach(case IN ITEMS identity kill9 disk_full refusals lock provenance)
  add_test(NAME cli_resume_${case}
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/resume_test.sh $<TARGET_FILE:fiberdem>
                   ${CMAKE_CURRENT_BINARY_DIR}/work_resume_${case} ${case})
  set_tests_properties(cli_resume_${case} PROPERTIES TIMEOUT 120 FAIL_REGULAR_EXPRESSION "FAIL \\[")
endforeach()

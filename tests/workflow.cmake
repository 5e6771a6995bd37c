# The campaign past one machine (docs/cluster.md), by tests/check_workflow.py:
# one `breccia run --quick` (the fixture) compared with the Snakemake workflow,
# a killed and re-run job, a one-node SLURM cluster on localhost, and the
# workflow's refusal of config keys it does not know. Exit 77
# is a skip (snakemake, slurm-wlm or munge missing, or a cluster that cannot
# run here: the test prints why).
if(NOT TARGET breccia_cli)
  return()
endif()
find_program(BRECCIA_WF_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT BRECCIA_WF_PYTHON)
  return()
endif()
set(_wf_drv ${CMAKE_CURRENT_SOURCE_DIR}/check_workflow.py)
set(_wf_args --breccia $<TARGET_FILE:breccia_cli> --work ${CMAKE_BINARY_DIR}/workflow-tests)
add_test(NAME workflow_reference COMMAND ${BRECCIA_WF_PYTHON} ${_wf_drv} reference ${_wf_args})
set_tests_properties(workflow_reference PROPERTIES FIXTURES_SETUP breccia_workflow_reference TIMEOUT 300 PROCESSORS 2
                     ENVIRONMENT "OMP_WAIT_POLICY=passive" LABELS end_to_end)
foreach(check snakemake kill slurm)
  add_test(NAME workflow_${check} COMMAND ${BRECCIA_WF_PYTHON} ${_wf_drv} ${check} ${_wf_args})
  # Each runs two tests at once: two processors, so that ctest -j 2 runs nothing beside it.
  set_tests_properties(workflow_${check} PROPERTIES FIXTURES_REQUIRED breccia_workflow_reference TIMEOUT 600
                       SKIP_RETURN_CODE 77 PROCESSORS 2 ENVIRONMENT "OMP_WAIT_POLICY=passive"
                       LABELS end_to_end)
endforeach()
# Another test kind through the workflow (its own tables, no table3.csv).
add_test(NAME workflow_kinds COMMAND ${BRECCIA_WF_PYTHON} ${_wf_drv} kinds ${_wf_args})
set_tests_properties(workflow_kinds PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77 PROCESSORS 2
                     ENVIRONMENT "OMP_WAIT_POLICY=passive" LABELS end_to_end)
# The workflow's config keys: a dry run, seconds, needs no reference.
add_test(NAME workflow_config COMMAND ${BRECCIA_WF_PYTHON} ${_wf_drv} config ${_wf_args})
set_tests_properties(workflow_config PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77 LABELS end_to_end)
# `breccia calibrate --plan-only`: batches of specs, needs no reference.
add_test(NAME workflow_calibrate COMMAND ${BRECCIA_WF_PYTHON} ${_wf_drv} calibrate ${_wf_args})
set_tests_properties(workflow_calibrate PROPERTIES TIMEOUT 600 PROCESSORS 2 ENVIRONMENT "OMP_WAIT_POLICY=passive"
                     LABELS end_to_end)

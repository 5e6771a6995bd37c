# Oedometer compression through the CLI (tests/check_oedometer_cli.py): the
# quick campaign's tables and figures, its plan units, merge, resume and run
# record, refusals.
if(NOT TARGET breccia_cli)
  return()
endif()
find_program(BRECCIA_OEDOMETER_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT BRECCIA_OEDOMETER_PYTHON)
  return()
endif()
foreach(check quick units refuse)
  add_test(NAME cli_oedometer_${check} COMMAND ${BRECCIA_OEDOMETER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_oedometer_cli.py
           ${check} --breccia $<TARGET_FILE:breccia_cli> --work ${CMAKE_BINARY_DIR}/cli-tests --source ${CMAKE_SOURCE_DIR})
  set_tests_properties(cli_oedometer_${check} PROPERTIES TIMEOUT 300 ENVIRONMENT "OMP_WAIT_POLICY=passive")
endforeach()

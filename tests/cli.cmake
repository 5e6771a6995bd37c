# The CLI end to end as a user meets it (tests/check_cli.py): the files a run
# writes, interruption and resume, progress, conventions, install.
if(NOT TARGET breccia_cli)
  return()
endif()
find_program(BRECCIA_CLI_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT BRECCIA_CLI_PYTHON)
  return()
endif()
foreach(check outputs interrupt resume progress conventions install dumps scenario_options small_example strength_law names lock)
  add_test(NAME cli_${check} COMMAND ${BRECCIA_CLI_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_cli.py ${check}
           --breccia $<TARGET_FILE:breccia_cli> --work ${CMAKE_BINARY_DIR}/cli-tests --source ${CMAKE_SOURCE_DIR}
           --build ${CMAKE_BINARY_DIR} --cmake ${CMAKE_COMMAND})
  set_tests_properties(cli_${check} PROPERTIES TIMEOUT 300 ENVIRONMENT "OMP_WAIT_POLICY=passive")
endforeach()
# Installing runs every component's install rules: not at once with capi_install.
# They build and load plain (uninstrumented) programs against the library: the
# ASan suite leaves them out (CMakePresets.json, label end_to_end).
set_tests_properties(cli_install PROPERTIES RESOURCE_LOCK capi_install LABELS end_to_end)
# Every snippet in README.md and docs/ compiled or run, every command line's
# options checked against the CLI's help (tests/check_docs.py).
if(TARGET breccia)
  set(_docs_fc "")
  if(CMAKE_Fortran_COMPILER)
    set(_docs_fc --fc ${CMAKE_Fortran_COMPILER})
  endif()
  add_test(NAME docs_snippets COMMAND ${BRECCIA_CLI_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_docs.py
           --source ${CMAKE_SOURCE_DIR} --breccia $<TARGET_FILE:breccia_cli> --lib $<TARGET_FILE:breccia>
           --work ${CMAKE_BINARY_DIR}/docs-snippets --cc ${CMAKE_C_COMPILER} ${_docs_fc})
  set_tests_properties(docs_snippets PROPERTIES TIMEOUT 300 LABELS end_to_end)
endif()

# Single-grain crushing through the CLI (tests/check_crush_cli.py): the quick
# campaign's tables and figures, its plan units and merge, refusals.
if(NOT TARGET breccia_cli)
  return()
endif()
find_program(BRECCIA_CRUSH_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT BRECCIA_CRUSH_PYTHON)
  return()
endif()
foreach(check quick units refuse files)
  add_test(NAME cli_crush_${check} COMMAND ${BRECCIA_CRUSH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_crush_cli.py
           ${check} --breccia $<TARGET_FILE:breccia_cli> --work ${CMAKE_BINARY_DIR}/cli-tests --source ${CMAKE_SOURCE_DIR})
  set_tests_properties(cli_crush_${check} PROPERTIES TIMEOUT 300 ENVIRONMENT "OMP_WAIT_POLICY=passive")
endforeach()
# examples/crushable_sand_*.toml: the same material in each test kind's file,
# and each file a valid scenario of its kind.
add_test(NAME crushable_sand_files COMMAND ${BRECCIA_CRUSH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_crushable_sand.py
         --source ${CMAKE_SOURCE_DIR} --breccia $<TARGET_FILE:breccia_cli>)

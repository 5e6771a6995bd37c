# The hostile-input pass (tests/check_hostile.py): every command that reads a
# file fed empty files, directories, fifos, dangling links, /dev/zero, 2 GiB
# sparse files, damaged checkpoints and records, edited plans and specs and
# absurd scenarios; each must be refused, naming the file, at once (1 s,
# 50 MB), writing nothing, never crash or hang. A sanitizer build keeps every
# check but the time and memory bounds.
if(NOT TARGET breccia_cli)
  return()
endif()
find_program(BRECCIA_CLI_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT BRECCIA_CLI_PYTHON)
  return()
endif()
set(_hostile_bounds "")
if(CMAKE_CXX_FLAGS MATCHES "sanitize")
  set(_hostile_bounds --no-bounds)
endif()
add_test(NAME cli_hostile COMMAND ${BRECCIA_CLI_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_hostile.py
         --breccia $<TARGET_FILE:breccia_cli> --work ${CMAKE_BINARY_DIR}/test_output/cli_hostile
         --source ${CMAKE_SOURCE_DIR} ${_hostile_bounds})
set_tests_properties(cli_hostile PROPERTIES TIMEOUT 300 ENVIRONMENT "OMP_WAIT_POLICY=passive")

# ctest: the C example, the Fortran example and the Python package run the same
# scene and must print the same `state_hash=` line. Run as:
#   cmake "-DCOMMANDS=cmd1 args|cmd2 args|..." -P compare_hashes.cmake
# (commands separated by '|', their arguments by spaces).
string(REPLACE "|" ";" commands "${COMMANDS}")
set(first "")
foreach(cmd IN LISTS commands)
  separate_arguments(argv UNIX_COMMAND "${cmd}")
  execute_process(COMMAND ${argv} OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${cmd} failed (${rc}):\n${out}\n${err}")
  endif()
  string(REGEX MATCH "state_hash=[0-9a-f]+" line "${out}")
  if(NOT line)
    message(FATAL_ERROR "${cmd} printed no state_hash=:\n${out}")
  endif()
  message(STATUS "${line}  <- ${cmd}")
  if(first STREQUAL "")
    set(first "${line}")
  elseif(NOT line STREQUAL first)
    message(FATAL_ERROR "hashes differ: ${first} vs ${line} (${cmd})")
  endif()
endforeach()

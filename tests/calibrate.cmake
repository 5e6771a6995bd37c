# `breccia calibrate --quick`: the calibration machinery end to end, resumed once
# (tests/check_calibration.py).
if(NOT TARGET breccia_cli)
  return()
endif()
find_program(BRECCIA_CAL_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT BRECCIA_CAL_PYTHON)
  return()
endif()
add_test(NAME calibrate_quick COMMAND ${BRECCIA_CAL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_calibration.py
         $<TARGET_FILE:breccia_cli> ${CMAKE_BINARY_DIR}/test-calibrate-quick)
# Whole campaigns, many times: the release suite runs it; the ASan suite
# (CMakePresets.json) leaves out the end_to_end label.
set_tests_properties(calibrate_quick PROPERTIES TIMEOUT 900 ENVIRONMENT "OMP_WAIT_POLICY=passive" LABELS end_to_end)

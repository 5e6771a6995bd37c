# Figures, snapshots and VTK export (docs/figures.md, docs/vtk.md): one quick
# campaign (the fixture) shared by every check; the checks themselves are in
# tools/plot/test_plot_outputs.py (Debian's python3-numpy, python3-matplotlib,
# python3-vtk9).
if(NOT TARGET breccia_cli)
  return()
endif()
find_program(BRECCIA_PLOT_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT BRECCIA_PLOT_PYTHON)
  return()
endif()
set(_plot_work ${CMAKE_BINARY_DIR}/plot-tests)
set(_plot_drv ${CMAKE_SOURCE_DIR}/tools/plot/test_plot_outputs.py)
set(_plot_args --breccia $<TARGET_FILE:breccia_cli> --work ${_plot_work})

add_test(NAME plot_campaign_run COMMAND ${BRECCIA_PLOT_PYTHON} ${_plot_drv} run ${_plot_args})
set_tests_properties(plot_campaign_run PROPERTIES FIXTURES_SETUP breccia_plot_campaign TIMEOUT 300)
foreach(check figures missing_package snapshot vtk)
  add_test(NAME plot_${check} COMMAND ${BRECCIA_PLOT_PYTHON} ${_plot_drv} ${check} ${_plot_args})
  set_tests_properties(plot_${check} PROPERTIES FIXTURES_REQUIRED breccia_plot_campaign TIMEOUT 300)
endforeach()
add_test(NAME plot_captions COMMAND ${BRECCIA_PLOT_PYTHON} ${_plot_drv} captions ${_plot_args})
set_tests_properties(plot_captions PROPERTIES TIMEOUT 120)
add_test(NAME plot_lower_bounds COMMAND ${BRECCIA_PLOT_PYTHON} ${_plot_drv} lower_bounds ${_plot_args})
set_tests_properties(plot_lower_bounds PROPERTIES TIMEOUT 120)
add_test(NAME plot_not_campaign COMMAND ${BRECCIA_PLOT_PYTHON} ${_plot_drv} not_campaign ${_plot_args})
set_tests_properties(plot_not_campaign PROPERTIES TIMEOUT 120)

# Binding tests: the Fortran module (gfortran), the Python package (Debian's
# /usr/bin/python3 + python3-numpy), the Julia package's ccalls checked
# against the header (Julia is not installed here), and the same scenes run
# from C, Fortran and Python giving the same state hash as each other and as
# the CLI.
if(NOT TARGET breccia)
  return()
endif()
set(BRECCIA_CAPI_TEST_DIR ${CMAKE_BINARY_DIR}/capi-tests)
file(MAKE_DIRECTORY ${BRECCIA_CAPI_TEST_DIR})
set(_src ${CMAKE_SOURCE_DIR})
include(${_src}/capi/tools/sanitizer_env.cmake)
set(_scenario ${_src}/examples/c/small_biaxial.toml)

find_program(BRECCIA_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT BRECCIA_PYTHON)
  find_program(BRECCIA_PYTHON NAMES python3)
endif()

# ---- the drift checks: header <-> Julia ccalls, Python prototypes, Fortran interfaces, C test ----
if(BRECCIA_PYTHON)
  foreach(what julia python fortran ctest)
    add_test(NAME bindings_api_${what}
             COMMAND ${BRECCIA_PYTHON} ${_src}/capi/tools/check_api.py --header ${_src}/include/breccia/breccia.h
                     --${what})
  endforeach()
endif()

# ---- Fortran ----------------------------------------------------------------------
include(CheckLanguage)
check_language(Fortran)
set(BRECCIA_HAVE_FORTRAN OFF)
if(CMAKE_Fortran_COMPILER)
  enable_language(Fortran)
  set(BRECCIA_HAVE_FORTRAN ON)
  set(_fdir ${CMAKE_BINARY_DIR}/capi-fortran-mod)
  add_library(breccia_fortran STATIC ${_src}/capi/fortran/breccia.f90)
  set_target_properties(breccia_fortran PROPERTIES Fortran_MODULE_DIRECTORY ${_fdir})
  target_include_directories(breccia_fortran INTERFACE ${_fdir})
  target_link_libraries(breccia_fortran PUBLIC breccia)
  set(_fortran_targets breccia_fortran)
  foreach(prog example_box example_biaxial test_breccia)
    add_executable(fortran_${prog} ${_src}/capi/fortran/${prog}.f90)
    target_link_libraries(fortran_${prog} PRIVATE breccia_fortran)
    list(APPEND _fortran_targets fortran_${prog})
  endforeach()
  # The directory's C/C++ warning flags mean nothing to gfortran: replace them.
  foreach(t ${_fortran_targets})
    set_property(TARGET ${t} PROPERTY COMPILE_OPTIONS -ffp-contract=off -std=f2018 -Wall)
  endforeach()
  add_test(NAME bindings_fortran_test COMMAND fortran_test_breccia WORKING_DIRECTORY ${BRECCIA_CAPI_TEST_DIR})
  add_test(NAME bindings_fortran_example COMMAND fortran_example_box 2000)
  set_tests_properties(bindings_fortran_example PROPERTIES PASS_REGULAR_EXPRESSION "state_hash=[0-9a-f]+")
else()
  message(STATUS "breccia: no Fortran compiler, the Fortran binding tests are skipped")
endif()

# ---- Python -----------------------------------------------------------------------
set(BRECCIA_HAVE_PYTHON OFF)
if(BRECCIA_PYTHON)
  execute_process(COMMAND ${BRECCIA_PYTHON} -c "import numpy" RESULT_VARIABLE _np OUTPUT_QUIET ERROR_QUIET)
  if(_np EQUAL 0)
    set(BRECCIA_HAVE_PYTHON ON)
  else()
    message(STATUS "breccia: ${BRECCIA_PYTHON} has no numpy, the Python binding tests are skipped")
  endif()
endif()
set(_pyenv BRECCIA_LIBRARY=$<TARGET_FILE:breccia> PYTHONPATH=${_src}/capi/python PYTHONDONTWRITEBYTECODE=1
    ${BRECCIA_SANITIZER_ENV})
set(_py ${CMAKE_COMMAND} -E env ${_pyenv} ${BRECCIA_PYTHON})
if(BRECCIA_HAVE_PYTHON)
  add_test(NAME bindings_python_test COMMAND ${_py} ${_src}/capi/python/tests/test_breccia.py
           WORKING_DIRECTORY ${BRECCIA_CAPI_TEST_DIR})
  add_test(NAME bindings_python_example COMMAND ${_py} ${_src}/capi/python/examples/box.py 2000)
  set_tests_properties(bindings_python_example PROPERTIES PASS_REGULAR_EXPRESSION "state_hash=[0-9a-f]+")
endif()

# ---- one scene, one hash: C, Fortran, Python (and the CLI for the biaxial test) ---------
string(REPLACE ";" " " _py_cmd "${_py}")
set(_box "$<TARGET_FILE:example_c_box> 5000")
set(_biax "$<TARGET_FILE:example_c_biaxial> ${_scenario}")
if(BRECCIA_HAVE_FORTRAN)
  string(APPEND _box "|$<TARGET_FILE:fortran_example_box> 5000")
  string(APPEND _biax "|$<TARGET_FILE:fortran_example_biaxial> ${_scenario}")
endif()
if(BRECCIA_HAVE_PYTHON)
  string(APPEND _box "|${_py_cmd} ${_src}/capi/python/examples/box.py 5000")
  string(APPEND _biax "|${_py_cmd} ${_src}/capi/python/examples/biaxial.py ${_scenario}")
endif()
if(TARGET breccia_cli)
  string(APPEND _biax "|$<TARGET_FILE:breccia_cli> run ${_scenario} --force --out ${BRECCIA_CAPI_TEST_DIR}/cli-small")
endif()
add_test(NAME bindings_same_hash_box COMMAND ${CMAKE_COMMAND} "-DCOMMANDS=${_box}"
         -P ${_src}/capi/tools/compare_hashes.cmake)
add_test(NAME bindings_same_hash_biaxial COMMAND ${CMAKE_COMMAND} "-DCOMMANDS=${_biax}"
         -P ${_src}/capi/tools/compare_hashes.cmake)
set_tests_properties(bindings_same_hash_box bindings_same_hash_biaxial PROPERTIES TIMEOUT 300)

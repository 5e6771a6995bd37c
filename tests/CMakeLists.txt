# One doctest program per tests/test_*.cpp; doctest's main lives in test_main.cpp.
add_library(breccia_test_main OBJECT test_main.cpp)
target_link_libraries(breccia_test_main PUBLIC doctest::doctest)
# The checkpoint fixture (a small world with every kind of state), for the tests
# and the fuzzers' seed corpus.
add_library(breccia_test_fixture STATIC sample_world.cpp)
target_link_libraries(breccia_test_fixture PUBLIC breccia_core)
target_include_directories(breccia_test_fixture PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
file(GLOB BRECCIA_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
list(REMOVE_ITEM BRECCIA_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/test_main.cpp)
foreach(src ${BRECCIA_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src} $<TARGET_OBJECTS:breccia_test_main>)
  target_link_libraries(${name} PRIVATE breccia_core breccia_test_fixture doctest::doctest)
  target_compile_definitions(${name} PRIVATE BRECCIA_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                             BRECCIA_BINARY_DIR="${CMAKE_BINARY_DIR}")
  add_test(NAME ${name} COMMAND ${name})
  # Passive waiting: OpenMP threads must not spin on a 2-core machine shared
  # with other tests.
  set_tests_properties(${name} PROPERTIES TIMEOUT 300 ENVIRONMENT "OMP_WAIT_POLICY=passive")
endforeach()
# Campaign-sized tests: the ASan suite leaves them out (CMakePresets.json).
set_tests_properties(test_servo test_flexible_shear PROPERTIES LABELS end_to_end)
# Extra tests (CLI, bindings) register themselves from tests/*.cmake.
file(GLOB BRECCIA_TEST_SCRIPTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(s ${BRECCIA_TEST_SCRIPTS})
  include(${s})
endforeach()

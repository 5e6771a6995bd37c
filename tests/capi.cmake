# C API tests (docs/c-api.md): the error-path test in C99, the C example, the
# exported symbols, and an install of the package used from outside.
if(NOT TARGET breccia)
  return()
endif()

set(BRECCIA_CAPI_TEST_DIR ${CMAKE_BINARY_DIR}/capi-tests)
file(MAKE_DIRECTORY ${BRECCIA_CAPI_TEST_DIR})

include(${CMAKE_SOURCE_DIR}/capi/tools/sanitizer_env.cmake)

# ---- every function with bad arguments: a status and a message, never a crash ----
add_executable(test_capi_errors ${CMAKE_SOURCE_DIR}/capi/tests/test_capi_errors.c)
set_target_properties(test_capi_errors PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(test_capi_errors PRIVATE -Werror)
find_package(Threads REQUIRED)
target_link_libraries(test_capi_errors PRIVATE breccia m Threads::Threads)
add_test(NAME capi_errors COMMAND test_capi_errors ${CMAKE_SOURCE_DIR}/examples/c/small_biaxial.toml WORKING_DIRECTORY ${BRECCIA_CAPI_TEST_DIR})

# ---- the C examples, as C99 against the shared library -----------------------------
file(GLOB BRECCIA_C_EXAMPLES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/examples/c/*.c)
foreach(src ${BRECCIA_C_EXAMPLES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(example_c_${name} ${src})
  set_target_properties(example_c_${name} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(example_c_${name} PRIVATE -Werror)
  target_link_libraries(example_c_${name} PRIVATE breccia)
  add_test(NAME capi_example_${name} COMMAND example_c_${name} WORKING_DIRECTORY ${BRECCIA_CAPI_TEST_DIR})
  set_tests_properties(capi_example_${name} PROPERTIES PASS_REGULAR_EXPRESSION "state_hash=[0-9a-f]+" TIMEOUT 300)
endforeach()

# ---- nm -D: nothing but brc_ -------------------------------------------------------
find_program(BRECCIA_NM NAMES nm)
if(BRECCIA_NM)
  add_test(NAME capi_symbols COMMAND ${CMAKE_COMMAND} -DLIB=$<TARGET_FILE:breccia> -DNM=${BRECCIA_NM}
           -P ${CMAKE_SOURCE_DIR}/capi/tools/check_symbols.cmake)
endif()

# ---- install, then build examples/c with find_package and with pkg-config -------------
if(PKG_CONFIG_EXECUTABLE)
  add_test(NAME capi_install COMMAND ${CMAKE_COMMAND}
           -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
           -DWORK_DIR=${BRECCIA_CAPI_TEST_DIR}/install
           -DC_COMPILER=${CMAKE_C_COMPILER} "-DC_FLAGS=${CMAKE_C_FLAGS}"
           "-DLINK_FLAGS=${CMAKE_EXE_LINKER_FLAGS}" -DPKG_CONFIG=${PKG_CONFIG_EXECUTABLE}
           -P ${CMAKE_SOURCE_DIR}/capi/tools/install_test.cmake)
  set_tests_properties(capi_install PROPERTIES TIMEOUT 300 RESOURCE_LOCK capi_install)
endif()
# The C API under faults, driven from C++ (it also crafts checkpoints with
# the core library).
if(TARGET test_capi_faults)
  target_link_libraries(test_capi_faults PRIVATE breccia)
endif()
if(TARGET test_capi_handles)
  target_link_libraries(test_capi_handles PRIVATE breccia)
endif()
if(TARGET test_capi_crush)
  target_link_libraries(test_capi_crush PRIVATE breccia)
endif()
if(TARGET test_capi_oedometer)
  target_link_libraries(test_capi_oedometer PRIVATE breccia)
endif()
# The C API fuzzer's committed corpus, replayed in every build (no clang
# needed): each input is a sequence of calls whose invariants must hold.
add_executable(capi_fuzz_corpus ${CMAKE_SOURCE_DIR}/fuzz/fuzz_capi.cpp ${CMAKE_SOURCE_DIR}/fuzz/replay_corpus.cpp)
target_link_libraries(capi_fuzz_corpus PRIVATE breccia)
file(GLOB BRECCIA_CAPI_CORPUS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/fuzz/corpus/capi/*)
add_test(NAME capi_fuzz_corpus COMMAND capi_fuzz_corpus ${BRECCIA_CAPI_CORPUS} WORKING_DIRECTORY ${BRECCIA_CAPI_TEST_DIR})
# Records written through the CLI replay through the C API and back.
if(TARGET test_journal_cross)
  target_link_libraries(test_journal_cross PRIVATE breccia)
  target_compile_definitions(test_journal_cross PRIVATE BRECCIA_CLI="$<TARGET_FILE:breccia_cli>")
  add_dependencies(test_journal_cross breccia_cli)
endif()

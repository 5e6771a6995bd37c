# libFuzzer targets for the file readers (docs/file-formats.md) and the C API
# (call sequences with invariants, docs/reliability.md). OFF by default;
# fuzz/run.sh configures a clang build with it ON and runs each target for a
# bounded time. Every fuzz/fuzz_*.cpp is one target (LLVMFuzzerTestOneInput).
option(BRECCIA_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(NOT BRECCIA_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "BRECCIA_FUZZ needs clang++ (-fsanitize=fuzzer); configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

set(BRECCIA_SAN_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
# The core is instrumented too (coverage for the fuzzer, ASan/UBSan checks), so
# the fuzzer is guided by and checks the readers themselves. Consumers of the
# core link the sanitizer runtimes through its interface.
target_compile_options(breccia_core PRIVATE -fsanitize=fuzzer-no-link ${BRECCIA_SAN_FLAGS})
target_link_options(breccia_core INTERFACE ${BRECCIA_SAN_FLAGS})

file(GLOB BRECCIA_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src ${BRECCIA_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${BRECCIA_SAN_FLAGS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer ${BRECCIA_SAN_FLAGS})
  target_link_libraries(${name} PRIVATE breccia_core)
  # The C API target drives the shared library (its call sequences).
  if(name STREQUAL "fuzz_capi")
    target_link_libraries(${name} PRIVATE breccia)
  endif()
endforeach()

# Regenerates the seed corpus (small valid files): fuzz_make_corpus DIR.
add_executable(breccia_make_corpus make_corpus.cpp ${CMAKE_SOURCE_DIR}/tests/sample_world.cpp)
target_include_directories(breccia_make_corpus PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(breccia_make_corpus PRIVATE breccia_core)

# ctest: installs the C API to a temporary prefix, then builds examples/c
# against it twice, with CMake find_package(breccia) and with pkg-config, and
# runs both builds (they must print the same state hash). Variables:
#   BUILD_DIR SOURCE_DIR WORK_DIR C_COMPILER C_FLAGS LINK_FLAGS PKG_CONFIG
function(run)
  execute_process(COMMAND ${ARGV} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " cmd "${ARGV}")
    message(FATAL_ERROR "failed (${rc}): ${cmd}\n${out}\n${err}")
  endif()
  set(run_out "${out}" PARENT_SCOPE)
endfunction()

set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix} --component breccia)
foreach(f include/breccia/breccia.h)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
file(GLOB_RECURSE pcs ${prefix}/*/breccia.pc)
file(GLOB_RECURSE configs ${prefix}/*/breccia-config.cmake)
file(GLOB_RECURSE libs ${prefix}/*/libbreccia.so.*)
if(NOT pcs OR NOT configs OR NOT libs)
  message(FATAL_ERROR "incomplete install: pc=${pcs} config=${configs} lib=${libs}")
endif()
list(GET pcs 0 pc)
get_filename_component(pcdir ${pc} DIRECTORY)
list(GET libs 0 lib)
get_filename_component(libdir ${lib} DIRECTORY)

# 1. CMake package
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/c -B ${WORK_DIR}/with-cmake -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_C_COMPILER=${C_COMPILER} "-DCMAKE_C_FLAGS=${C_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${LINK_FLAGS}"
    -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/with-cmake)
run(${WORK_DIR}/with-cmake/box 200)
string(REGEX MATCH "state_hash=[0-9a-f]+" h_cmake "${run_out}")
message(STATUS "find_package build: ${h_cmake}")

# 2. pkg-config (a plain compiler call, as a Makefile would do it)
run(${CMAKE_COMMAND} -E env PKG_CONFIG_PATH=${pcdir} ${PKG_CONFIG} --cflags breccia)
string(STRIP "${run_out}" cflags)
run(${CMAKE_COMMAND} -E env PKG_CONFIG_PATH=${pcdir} ${PKG_CONFIG} --libs breccia)
string(STRIP "${run_out}" libs_flags)
separate_arguments(cflags UNIX_COMMAND "${cflags}")
separate_arguments(libs_flags UNIX_COMMAND "${libs_flags}")
separate_arguments(extra_c UNIX_COMMAND "${C_FLAGS}")
separate_arguments(extra_l UNIX_COMMAND "${LINK_FLAGS}")
run(${C_COMPILER} -std=c99 ${extra_c} ${cflags} ${SOURCE_DIR}/examples/c/box.c ${libs_flags} ${extra_l}
    -o ${WORK_DIR}/box-pkgconfig)
run(${CMAKE_COMMAND} -E env LD_LIBRARY_PATH=${libdir} ${WORK_DIR}/box-pkgconfig 200)
string(REGEX MATCH "state_hash=[0-9a-f]+" h_pc "${run_out}")
message(STATUS "pkg-config build:   ${h_pc}")
if(NOT h_cmake OR NOT h_cmake STREQUAL h_pc)
  message(FATAL_ERROR "the two installed builds disagree: '${h_cmake}' vs '${h_pc}'")
endif()

# The C examples, built against an installed breccia:
#   cmake -S examples/c -B build-examples -DCMAKE_PREFIX_PATH=/path/to/prefix
#   cmake --build build-examples && build-examples/box
# (inside the project's own build they are built by tests/capi.cmake instead).
cmake_minimum_required(VERSION 3.16)
project(breccia_c_examples LANGUAGES C)
find_package(breccia 0.2 REQUIRED)
foreach(example box biaxial)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${example}.c)
    add_executable(${example} ${example}.c)
    set_target_properties(${example} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
    target_link_libraries(${example} PRIVATE breccia::breccia)
  endif()
endforeach()

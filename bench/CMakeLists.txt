# One Google Benchmark program per bench/bench_*.cpp; `make bench` runs them all.
file(GLOB BRECCIA_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${BRECCIA_BENCHES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE breccia_core benchmark::benchmark)
endforeach()

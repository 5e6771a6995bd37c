# One Google Benchmark program per bench/bench_*.cpp; `make bench` runs them all.
# bench/report.py turns their JSON into the tables and the plot of
# docs/performance.md; bench/peers/run_peers.sh runs the Box2D comparison.
file(GLOB BRECCIA_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${BRECCIA_BENCHES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE breccia_core benchmark::benchmark)
endforeach()
# What the no-FMA rule costs: the AVX-512 kernel compiled with contraction,
# for bench_determinism only (never linked into the library).
if(TARGET bench_determinism)
  target_sources(bench_determinism PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fma_kernel_avx512.cpp)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/fma_kernel_avx512.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx512f;-mavx512dq;-mavx512vl;-mfma;-ffp-contract=fast")
endif()

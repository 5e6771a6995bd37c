# BRECCIA_SANITIZER_ENV: environment for programs that load an ASan-instrumented
# libbreccia from an uninstrumented host (python3): the sanitizer runtime must
# be loaded first, and with it the C++ runtime (ASan intercepts __cxa_throw
# only if libstdc++ is there when it starts). The host's own leaks are not ours.
set(BRECCIA_SANITIZER_ENV "")
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address")
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE _breccia_asan OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
                  OUTPUT_VARIABLE _breccia_stdcxx OUTPUT_STRIP_TRAILING_WHITESPACE)
  get_filename_component(_breccia_asan "${_breccia_asan}" REALPATH)
  get_filename_component(_breccia_stdcxx "${_breccia_stdcxx}" REALPATH)
  set(BRECCIA_SANITIZER_ENV "LD_PRELOAD=${_breccia_asan}:${_breccia_stdcxx}" "ASAN_OPTIONS=detect_leaks=0")
endif()

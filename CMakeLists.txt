cmake_minimum_required(VERSION 3.25)
project(breccia VERSION 0.2.0 LANGUAGES C CXX)

# Build settings shared by every target. Determinism (docs/determinism.md) needs
# -ffp-contract=off and no fast-math everywhere the step path is compiled.
# -fno-math-errno changes no result (sqrt is IEEE's either way); it lets sqrt
# stay one instruction, so that loops holding one vectorise.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

add_compile_options(-ffp-contract=off -fno-fast-math -fno-math-errno -Wall -Wextra -Wpedantic
                    -Wshadow -Wno-unknown-pragmas)
option(BRECCIA_WERROR "Treat warnings as errors" OFF)
if(BRECCIA_WERROR)
  add_compile_options(-Werror)
endif()

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(cereal REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)

# ---- the C++ core: one static library, every lib/<layer>/*.cpp ----------------
file(GLOB_RECURSE BRECCIA_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/lib/*.cpp)
list(FILTER BRECCIA_CORE_SOURCES EXCLUDE REGEX "_(avx2|avx512)\\.cpp$")
# SIMD variants: the same kernel source compiled per instruction set and chosen
# at run time (lib/collide/simd_dispatch.cpp). No -mfma: a fused multiply-add
# would round differently from the scalar path.
file(GLOB_RECURSE BRECCIA_AVX2_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/lib/*_avx2.cpp)
file(GLOB_RECURSE BRECCIA_AVX512_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/lib/*_avx512.cpp)
set_source_files_properties(${BRECCIA_AVX2_SOURCES} PROPERTIES COMPILE_OPTIONS "-mavx2;-mno-fma")
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  # clang's AVX-512F implies FMA; -ffp-contract=off keeps it unused.
  set_source_files_properties(${BRECCIA_AVX512_SOURCES} PROPERTIES COMPILE_OPTIONS "-mavx512f;-mavx512dq;-mavx512vl")
else()
  set_source_files_properties(${BRECCIA_AVX512_SOURCES} PROPERTIES COMPILE_OPTIONS "-mavx512f;-mavx512dq;-mavx512vl;-mno-fma")
endif()
# The wide bond kernels' selects become blends only when the compiler may
# evaluate both sides (no trap can be observed: the values are the same).
file(GLOB BRECCIA_BOND_KERNEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/lib/force/bond_kernel_*.cpp)
set_property(SOURCE ${BRECCIA_BOND_KERNEL_SOURCES} APPEND PROPERTY COMPILE_OPTIONS "-fno-trapping-math")
# The paper's campaigns are embedded in the library: examples/paper.toml (the
# calibrated reproduction) and examples/paper_literal.toml (Tables 1-2 as printed).
file(READ ${CMAKE_SOURCE_DIR}/examples/paper.toml BRECCIA_PAPER_TOML)
file(READ ${CMAKE_SOURCE_DIR}/examples/paper_literal.toml BRECCIA_PAPER_LITERAL_TOML)
configure_file(${CMAKE_SOURCE_DIR}/lib/app/paper_toml.cpp.in ${CMAKE_BINARY_DIR}/generated/paper_toml.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/examples/paper.toml
             ${CMAKE_SOURCE_DIR}/examples/paper_literal.toml)
add_library(breccia_core STATIC ${BRECCIA_CORE_SOURCES} ${BRECCIA_AVX2_SOURCES} ${BRECCIA_AVX512_SOURCES}
            ${CMAKE_BINARY_DIR}/generated/paper_toml.cpp)
target_include_directories(breccia_core PUBLIC ${CMAKE_SOURCE_DIR}/lib ${CMAKE_SOURCE_DIR}/include)
target_compile_options(breccia_core PRIVATE -fvisibility=hidden -fvisibility-inlines-hidden)
target_compile_definitions(breccia_core PUBLIC BRECCIA_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(breccia_core PUBLIC OpenMP::OpenMP_CXX Eigen3::Eigen cereal::cereal
                      tomlplusplus::tomlplusplus PkgConfig::ZSTD PkgConfig::XXHASH
                      nlohmann_json::nlohmann_json)

# ---- the C API: the shared library with only brc_ symbols ---------------------
file(GLOB BRECCIA_CAPI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/capi/*.cpp)
if(BRECCIA_CAPI_SOURCES)
  # One set of objects for the shared library and the CLI, which links them
  # so that `breccia replay` knows the C API's journalled calls.
  add_library(breccia_capi_objects OBJECT ${BRECCIA_CAPI_SOURCES})
  target_link_libraries(breccia_capi_objects PRIVATE breccia_core)
  set_target_properties(breccia_capi_objects PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  add_library(breccia SHARED $<TARGET_OBJECTS:breccia_capi_objects>)
  add_library(breccia::breccia ALIAS breccia)
  target_include_directories(breccia PUBLIC
    $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(breccia PRIVATE breccia_core)
  set_target_properties(breccia PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  if(EXISTS ${CMAKE_SOURCE_DIR}/capi/breccia.map)
    target_link_options(breccia PRIVATE -Wl,--version-script=${CMAKE_SOURCE_DIR}/capi/breccia.map)
  endif()
endif()

# ---- the CLI ------------------------------------------------------------------
file(GLOB BRECCIA_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tools/*.cpp)
if(BRECCIA_TOOL_SOURCES)
  add_executable(breccia_cli ${BRECCIA_TOOL_SOURCES})
  set_target_properties(breccia_cli PROPERTIES OUTPUT_NAME breccia)
  target_link_libraries(breccia_cli PRIVATE breccia_core CLI11::CLI11)
  if(TARGET breccia_capi_objects)
    target_sources(breccia_cli PRIVATE $<TARGET_OBJECTS:breccia_capi_objects>)
  endif()
  # breccia(1), made from the CLI's help (cmake/man_page.cmake).
  add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/man/breccia.1
    COMMAND ${CMAKE_COMMAND} -DBRECCIA=$<TARGET_FILE:breccia_cli> -DOUT=${CMAKE_BINARY_DIR}/man/breccia.1
            -DVERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/man_page.cmake
    DEPENDS breccia_cli ${CMAKE_SOURCE_DIR}/cmake/man_page.cmake VERBATIM)
  add_custom_target(breccia_man ALL DEPENDS ${CMAKE_BINARY_DIR}/man/breccia.1)
endif()

# ---- tests: each tests/test_*.cpp is one doctest program ----------------------
include(CTest)
if(BUILD_TESTING)
  find_package(doctest REQUIRED)
  add_subdirectory(tests)
endif()

option(BRECCIA_BENCH "Build the Google Benchmark programs" ON)
find_package(benchmark QUIET)
if(BRECCIA_BENCH AND benchmark_FOUND)
  add_subdirectory(bench)
endif()

if(EXISTS ${CMAKE_SOURCE_DIR}/cmake/install.cmake)
  include(${CMAKE_SOURCE_DIR}/cmake/install.cmake)
endif()

if(EXISTS ${CMAKE_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()

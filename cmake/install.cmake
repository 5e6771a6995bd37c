# Install rules of the C API (docs/c-api.md, "Installing"): the shared library
# with its SONAME links, the one public header, a CMake package
# (find_package(breccia) -> target breccia::breccia) and a pkg-config file.
# Everything is in the install component `breccia`, so
#   cmake --install build --prefix /opt/breccia --component breccia
# installs exactly the C API. The binding sources go to share/breccia/.
#
# The program (component `cli`): bin/breccia, the plotting scripts it runs
# (share/breccia/plot, where it looks for them), its man page made from its
# help, and docs/outputs.md.
if(TARGET breccia_cli)
  install(TARGETS breccia_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT cli)
  install(FILES ${CMAKE_SOURCE_DIR}/tools/plot/breccia_plot.py ${CMAKE_SOURCE_DIR}/tools/plot/campaign_figures.py
                ${CMAKE_SOURCE_DIR}/tools/plot/plot_style.py ${CMAKE_SOURCE_DIR}/tools/plot/snapshot_figure.py
          DESTINATION ${CMAKE_INSTALL_DATADIR}/breccia/plot COMPONENT cli)
  install(FILES ${CMAKE_BINARY_DIR}/man/breccia.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT cli)
  install(FILES ${CMAKE_SOURCE_DIR}/docs/outputs.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT cli)
endif()
if(NOT TARGET breccia)
  return()
endif()
include(CMakePackageConfigHelpers)

file(STRINGS ${CMAKE_SOURCE_DIR}/include/breccia/breccia.h _breccia_abi REGEX "^#define BRC_ABI_VERSION [0-9]+")
string(REGEX REPLACE "^#define BRC_ABI_VERSION ([0-9]+).*" "\\1" BRECCIA_ABI_VERSION "${_breccia_abi}")

set(BRECCIA_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/breccia)
set(BRECCIA_PKGCONFIG_DIR ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

install(TARGETS breccia EXPORT breccia-targets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT breccia NAMELINK_COMPONENT breccia
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT breccia
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT breccia
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${CMAKE_SOURCE_DIR}/include/breccia/breccia.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/breccia COMPONENT breccia)
install(EXPORT breccia-targets NAMESPACE breccia:: FILE breccia-targets.cmake
  DESTINATION ${BRECCIA_CMAKE_DIR} COMPONENT breccia)

configure_package_config_file(${CMAKE_SOURCE_DIR}/capi/breccia-config.cmake.in
  ${CMAKE_BINARY_DIR}/capi/breccia-config.cmake INSTALL_DESTINATION ${BRECCIA_CMAKE_DIR})
# 0.x: a minor release may break the ABI (BRC_ABI_VERSION says), so only the
# same major.minor is compatible; from 1.0 on, the same major.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(_breccia_compat SameMinorVersion)
else()
  set(_breccia_compat SameMajorVersion)
endif()
write_basic_package_version_file(${CMAKE_BINARY_DIR}/capi/breccia-config-version.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY ${_breccia_compat})
install(FILES ${CMAKE_BINARY_DIR}/capi/breccia-config.cmake ${CMAKE_BINARY_DIR}/capi/breccia-config-version.cmake
  DESTINATION ${BRECCIA_CMAKE_DIR} COMPONENT breccia)

# pkg-config: relocatable (prefix found from the .pc file's own directory), so
# the installed tree works wherever it is copied.
file(RELATIVE_PATH BRECCIA_PC_TO_PREFIX /root/${BRECCIA_PKGCONFIG_DIR} /root)
string(REGEX REPLACE "/$" "" BRECCIA_PC_TO_PREFIX "${BRECCIA_PC_TO_PREFIX}")
configure_file(${CMAKE_SOURCE_DIR}/capi/breccia.pc.in ${CMAKE_BINARY_DIR}/capi/breccia.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/capi/breccia.pc DESTINATION ${BRECCIA_PKGCONFIG_DIR} COMPONENT breccia)

# The bindings, as sources (a Fortran .mod file is compiler-specific).
if(EXISTS ${CMAKE_SOURCE_DIR}/capi/fortran/breccia.f90)
  install(FILES ${CMAKE_SOURCE_DIR}/capi/fortran/breccia.f90
    DESTINATION ${CMAKE_INSTALL_DATADIR}/breccia/fortran COMPONENT breccia)
endif()
# The Python package where Debian's python3 looks (lib/python3/dist-packages:
# importable at once for the prefix /usr; for another, that folder under it on
# PYTHONPATH). It finds <prefix>/lib/libbreccia.so from there.
if(EXISTS ${CMAKE_SOURCE_DIR}/capi/python/breccia/__init__.py)
  install(DIRECTORY ${CMAKE_SOURCE_DIR}/capi/python/breccia
    DESTINATION lib/python3/dist-packages COMPONENT breccia
    PATTERN "__pycache__" EXCLUDE PATTERN "*.pyc" EXCLUDE)
endif()
if(EXISTS ${CMAKE_SOURCE_DIR}/capi/julia/Breccia.jl/Project.toml)
  install(DIRECTORY ${CMAKE_SOURCE_DIR}/capi/julia/Breccia.jl
    DESTINATION ${CMAKE_INSTALL_DATADIR}/breccia/julia COMPONENT breccia)
endif()

# USER-RBC install rules and the Debian package (included by the top-level CMakeLists.txt)
#
#   cmake --install <build> --prefix <dir>     bin/lmp_rbc (system flavour), bin/userrbc,
#                                              lib/lammps/plugins/rbcplugin.so,
#                                              share/user-rbc/{potentials,examples,src/USER-RBC},
#                                              share/doc/user-rbc (style docs), lib/python3/dist-packages/userrbc
#   cpack -G DEB  (in the build dir)          user-rbc_<version>_<arch>.deb for /usr, system flavour only
#
# Decks take the data folder as -var rbc_root <prefix>/share/user-rbc; their default ../.. also holds when they
# run from <prefix>/share/user-rbc/examples/<x>/, as it does in a checkout.
include(GNUInstallDirs)
set(RBC_VERSION 0.1.0)
set(RBC_INSTALL_PLUGINDIR "lib/lammps/plugins" CACHE STRING "plugin folder (relative to the prefix) for LAMMPS_PLUGIN_PATH")
set(RBC_INSTALL_DATADIR "${CMAKE_INSTALL_DATADIR}/user-rbc" CACHE STRING "potentials, examples, package sources (= rbc_root)")
set(RBC_INSTALL_DOCDIR "${CMAKE_INSTALL_DATADIR}/doc/user-rbc" CACHE STRING "style docs")
set(RBC_INSTALL_PYTHONDIR "lib/python3/dist-packages" CACHE STRING "the userrbc Python package (Debian's python3 path under /usr)")
option(RBC_INSTALL_PYTHON "install the userrbc Python package and the bin/userrbc command" ON)

# installed lmp_rbc/plugin find a LAMMPS outside the system directories (CMAKE_PREFIX_PATH) through their RPATH
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH ON)
if(TARGET lmp_rbc)
  set_target_properties(lmp_rbc PROPERTIES INSTALL_RPATH_USE_LINK_PATH ON)
  install(TARGETS lmp_rbc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
set_target_properties(rbcplugin PROPERTIES INSTALL_RPATH_USE_LINK_PATH ON)
install(TARGETS rbcplugin LIBRARY DESTINATION ${RBC_INSTALL_PLUGINDIR})

install(DIRECTORY ${CMAKE_SOURCE_DIR}/potentials DESTINATION ${RBC_INSTALL_DATADIR})
# the example decks with their reference logs and scripts; not the outputs of runs made in a checkout
install(DIRECTORY ${CMAKE_SOURCE_DIR}/examples DESTINATION ${RBC_INSTALL_DATADIR} USE_SOURCE_PERMISSIONS
        PATTERN "__pycache__" EXCLUDE PATTERN "*.pyc" EXCLUDE PATTERN "*.dump" EXCLUDE PATTERN "log.lammps" EXCLUDE
        PATTERN "data.suspension" EXCLUDE PATTERN "suspension.json" EXCLUDE PATTERN "case.vars" EXCLUDE
        PATTERN "sed.dat" EXCLUDE PATTERN "profile.txt" EXCLUDE PATTERN "viscosity.txt" EXCLUDE)
# the package sources, for an in-tree LAMMPS build ("make yes-user-rbc") and for userrbc's style list
install(DIRECTORY ${RBC_PKG_DIR} DESTINATION ${RBC_INSTALL_DATADIR}/src FILES_MATCHING PATTERN "*.h" PATTERN "*.cpp")
install(DIRECTORY ${CMAKE_SOURCE_DIR}/doc/ DESTINATION ${RBC_INSTALL_DOCDIR})
install(FILES ${CMAKE_SOURCE_DIR}/README.md DESTINATION ${RBC_INSTALL_DOCDIR})

if(RBC_INSTALL_PYTHON)
  install(DIRECTORY ${CMAKE_SOURCE_DIR}/python/userrbc DESTINATION ${RBC_INSTALL_PYTHONDIR}
          PATTERN "__pycache__" EXCLUDE PATTERN "*.pyc" EXCLUDE)
  configure_file(${CMAKE_SOURCE_DIR}/cmake/userrbc.in ${CMAKE_BINARY_DIR}/userrbc @ONLY)
  install(PROGRAMS ${CMAKE_BINARY_DIR}/userrbc DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# ---- Debian package: the system flavour (Debian's LAMMPS) installed under /usr ----
if(RBC_LAMMPS STREQUAL "system")
  set(CPACK_GENERATOR DEB)
  set(CPACK_PACKAGE_NAME user-rbc)
  set(CPACK_PACKAGE_VERSION ${RBC_VERSION})
  set(CPACK_PACKAGE_CONTACT "USER-RBC developers <user-rbc@localhost>")
  set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "red blood cell membranes and SDPD suspensions for LAMMPS (lmp_rbc, plugin, userrbc)")
  set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
  set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
  set(CPACK_DEBIAN_PACKAGE_SECTION science)
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)    # liblammps0, libopenmpi3, libstdc++ ... from the binaries
  set(CPACK_DEBIAN_PACKAGE_DEPENDS
      "lammps, liblammps0, openmpi-bin, python3, python3-numpy, python3-scipy, python3-matplotlib, python3-skimage, python3-pil")
  configure_file(${CMAKE_SOURCE_DIR}/cmake/deb-prerm.in ${CMAKE_BINARY_DIR}/deb/prerm @ONLY)
  set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${CMAKE_BINARY_DIR}/deb/prerm)
  set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
  include(CPack)
endif()

# CPack: `cpack -G DEB` in the build directory makes hfx_<version>_<arch>.deb, one package with
# the command, its module, the libraries, the headers, the CMake and pkg-config files, the
# OCIO config and (when present) the Python package, installed under /usr.
set(CPACK_PACKAGE_NAME hfx)
set(CPACK_PACKAGE_VENDOR "hfx")
set(CPACK_PACKAGE_CONTACT "hfx maintainers <hfx@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "HyperFun (FRep) models to OpenVDB, meshes and POV-Ray")
set(CPACK_PACKAGE_DESCRIPTION
    "hfx parses, checks, compiles and evaluates HyperFun models (function representation with attributes) and bakes them into OpenVDB volumes, coloured meshes and POV-Ray include files. It ships the hfx command, the C and C++ libraries with their headers, CMake and pkg-config files, and the Python package.")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# Runtime dependencies from the ELF files themselves: dpkg-shlibdeps maps libopenvdb.so.10.0,
# libtbb.so.12, libOpenColorIO.so.2.1, libOpenMeshCore.so.9.0, libpng16.so.16, ... to their
# Debian 12 packages (libopenvdb10.0, libtbb12, libopencolorio2.1, libopenmesh1, libpng16-16).
# Our own libraries are in the package (the private directory below).
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS_PRIVATE_DIRS ${PROJECT_BINARY_DIR} ${PROJECT_BINARY_DIR}/core
    ${PROJECT_BINARY_DIR}/colorspaces ${PROJECT_BINARY_DIR}/plugins/povray ${PROJECT_BINARY_DIR}/plugins/vdb_export
    ${PROJECT_BINARY_DIR}/plugins/mesh ${PROJECT_BINARY_DIR}/capi)
if(HFX_HAVE_PYTHON_PACKAGE)
  set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3, python3-numpy")
endif()
include(CPack)

# The hfx libraries as shared libraries, and what `cmake --install` and CPack put where.
# Included by the top-level CMakeLists.txt after every library target exists, so the
# library folders keep only what they build from what.
#
# One copy of the core in a process: libhfx_core.so (and libhfx_color, libhfx_povray,
# libhfx_vdb, libhfx_mesh) are shared by the hfx binary, its module hfx-vdb-commands.so and
# libhfx.so (the C API), so statics such as the JIT cache and the library table exist once.
include(GNUInstallDirs)


# target -> the name of its imported target hfx::NAME
set(HFX_LIBRARY_TARGETS hfx_core hfx_color hfx_povray hfx_vdb hfx_mesh hfx)
set(HFX_EXPORT_NAMES core color povray vdb mesh capi)

foreach(target name IN ZIP_LISTS HFX_LIBRARY_TARGETS HFX_EXPORT_NAMES)
  if(NOT TARGET ${target})
    message(FATAL_ERROR "HfxInstall.cmake: no target ${target}")
  endif()
  get_target_property(_type ${target} TYPE)
  if(NOT _type STREQUAL "SHARED_LIBRARY")
    message(FATAL_ERROR "${target} must be a SHARED library (one core per process), it is ${_type}")
  endif()
  set_target_properties(${target} PROPERTIES
    EXPORT_NAME ${name}
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}
    # Found beside each other in the install tree; the build tree uses CMake's build RPATH.
    INSTALL_RPATH "$ORIGIN")
  # Internal calls stay direct calls (and inlinable) as in the static build: nothing may
  # interpose on a function of an hfx library (docs/PERFORMANCE.md measured the difference).
  target_compile_options(${target} PRIVATE -fno-semantic-interposition)
  target_link_options(${target} PRIVATE -Wl,-Bsymbolic-functions -Wl,--no-undefined)
  # The folders give their public include/ directories as source paths: for the exported
  # targets those are the build interface, and <prefix>/include the install interface.
  get_target_property(_dirs ${target} INTERFACE_INCLUDE_DIRECTORIES)
  set(_wrapped "")
  foreach(_d IN LISTS _dirs)
    if(_d MATCHES "^\\$<")
      list(APPEND _wrapped "${_d}")
    else()
      list(APPEND _wrapped "$<BUILD_INTERFACE:${_d}>")
    endif()
  endforeach()
  list(APPEND _wrapped "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
  set_target_properties(${target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_wrapped}")
endforeach()


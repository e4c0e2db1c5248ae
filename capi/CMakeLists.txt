# libhfx.so: the C API (include/hfx/hfx.h) over the core and the host libraries, for hosts
# in any language (ctypes, the Blender add-on, pipeline tools). Only the hfx_* C functions
# are exported; the C++ inside stays private to the library.
file(GLOB HFX_CAPI_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(hfx SHARED ${HFX_CAPI_SOURCES})
target_link_libraries(hfx PRIVATE hfx_core hfx_color hfx_povray hfx_vdb hfx_mesh)
target_include_directories(hfx PUBLIC include)
target_compile_definitions(hfx PRIVATE HFX_BUILDING_LIBRARY=1)
target_compile_options(hfx PRIVATE ${HFX_WARNINGS})
set_target_properties(hfx PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0 CXX_VISIBILITY_PRESET hidden
                                     LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_options(hfx PRIVATE -Wl,--exclude-libs,ALL)

# hfx_vdb: sampled blocks -> OpenVDB grids (level set, fog, attributes) and .vdb files.
# OpenVDB stays inside this folder (and plugins/mesh/src/polygonize.cpp, which samples with
# src/level_set.h): the public header include/hfx/vdb/bake.h has no OpenVDB
# types, and only a few .cpp files here include OpenVDB (each costs ~30 s and 1.3 GB to build).
list(APPEND CMAKE_MODULE_PATH "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenVDB")
find_package(OpenVDB 10 REQUIRED)

file(GLOB HFX_VDB_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(hfx_vdb SHARED ${HFX_VDB_SOURCES})
target_include_directories(hfx_vdb PUBLIC include)
# src/ holds the internal headers (level_set.h, ...) for the plugin's own files only.
target_include_directories(hfx_vdb PRIVATE src)
target_link_libraries(hfx_vdb PUBLIC hfx_core PRIVATE hfx_color OpenVDB::openvdb)
target_compile_options(hfx_vdb PRIVATE ${HFX_WARNINGS})
# The band's distance kernel takes square roots of sums of squares (never negative): without
# errno the compiler vectorises it.
set_source_files_properties(src/band_distance.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)

if(HFX_BUILD_TESTS)
  add_subdirectory(tests)
endif()

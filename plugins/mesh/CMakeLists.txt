# hfx_mesh: mesh files (OpenMesh behind include/hfx/mesh/mesh_io.h) and painting meshes with
# a model's attributes (include/hfx/mesh/paint.h). No OpenVDB here: the polygoniser lives in
# plugins/vdb_export (hfx/vdb/mesh.h).
find_package(OpenMesh REQUIRED CONFIG PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenMesh)

file(GLOB HFX_MESH_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(hfx_mesh SHARED ${HFX_MESH_SOURCES})
target_include_directories(hfx_mesh PUBLIC include PRIVATE src)
target_link_libraries(hfx_mesh PUBLIC hfx_core hfx_color PRIVATE OpenMeshCore)
target_compile_options(hfx_mesh PRIVATE ${HFX_WARNINGS})

if(HFX_BUILD_TESTS)
  add_subdirectory(tests)
endif()

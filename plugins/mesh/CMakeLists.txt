# hfx_mesh: polygonising a model's surface (OpenVDB's volumeToMesh behind
# include/hfx/mesh/polygonize.h), moving vertices onto F = 0 (project.h), painting meshes with a
# model's attributes (paint.h), mesh files (OpenMesh behind mesh_io.h), and the
# whole chain as one request (make_mesh.h). OpenVDB and OpenMesh are private: only src/polygonize.cpp
# includes OpenVDB (~30 s to build), only src/mesh_io.cpp OpenMesh. The sampling is the bake's
# first phase (plugins/vdb_export's internal level_set.h, hfx_vdb).
list(APPEND CMAKE_MODULE_PATH "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenVDB")
find_package(OpenVDB 10 REQUIRED)
find_package(OpenMesh REQUIRED CONFIG PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenMesh)

file(GLOB HFX_MESH_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(hfx_mesh SHARED ${HFX_MESH_SOURCES})
target_include_directories(hfx_mesh PUBLIC include PRIVATE src ${CMAKE_SOURCE_DIR}/plugins/vdb_export/src)
target_link_libraries(hfx_mesh PUBLIC hfx_core hfx_color PRIVATE hfx_vdb OpenVDB::openvdb OpenMeshCore)
target_compile_options(hfx_mesh PRIVATE ${HFX_WARNINGS})
# Under ASan GCC 12 inlines OpenMesh's property vectors differently and warns that they copy
# a default-constructed VectorT (OpenMesh leaves its vectors' elements uninitialized by design).
if(HFX_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(hfx_mesh PRIVATE -Wno-maybe-uninitialized)
endif()

if(HFX_BUILD_TESTS)
  add_subdirectory(tests)
endif()

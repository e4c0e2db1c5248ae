file(GLOB HFX_CLI_SOURCES CONFIGURE_DEPENDS *.cpp)
find_package(PNG REQUIRED)
# vdb, mesh and paint need OpenVDB and OpenMesh: a module loaded on demand (vdb_commands.h),
# so that the other commands do not pay OpenVDB's start-up.
set(HFX_CLI_MODULE_SOURCES cmd_vdb.cpp cmd_mesh.cpp cmd_paint.cpp mesh_options.cpp vdb_commands_module.cpp)
list(TRANSFORM HFX_CLI_MODULE_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
list(REMOVE_ITEM HFX_CLI_SOURCES ${HFX_CLI_MODULE_SOURCES})

add_library(hfx_vdb_commands MODULE ${HFX_CLI_MODULE_SOURCES} common.cpp args.cpp progress.cpp)
set_target_properties(hfx_vdb_commands PROPERTIES OUTPUT_NAME hfx-vdb-commands PREFIX "" CXX_VISIBILITY_PRESET hidden
                                                  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(hfx_vdb_commands PRIVATE hfx_core hfx_color hfx_vdb hfx_mesh)
target_include_directories(hfx_vdb_commands PRIVATE ${CMAKE_SOURCE_DIR}/core/src)
target_compile_options(hfx_vdb_commands PRIVATE ${HFX_WARNINGS})
target_link_options(hfx_vdb_commands PRIVATE -Wl,--exclude-libs,ALL)

add_executable(hfx_cli ${HFX_CLI_SOURCES})
set_target_properties(hfx_cli PROPERTIES OUTPUT_NAME hfx RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(hfx_cli PRIVATE hfx_core hfx_color hfx_povray PNG::PNG ${CMAKE_DL_LIBS})
target_include_directories(hfx_cli PRIVATE ${CMAKE_SOURCE_DIR}/core/src)
target_compile_options(hfx_cli PRIVATE ${HFX_WARNINGS})
add_dependencies(hfx_cli hfx_vdb_commands)

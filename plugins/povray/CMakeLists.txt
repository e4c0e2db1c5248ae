# hfx_povray: POV-Ray include files (SDL functions, df3 bakes). Writes text and df3 files
# only; no POV-Ray header or library is needed to build it.
file(GLOB HFX_POVRAY_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(hfx_povray SHARED ${HFX_POVRAY_SOURCES})
# core/src: ir/op_kernels.h, the ops' kernels, which the SDL writer instantiates (sdl_value.h).
target_include_directories(hfx_povray PUBLIC include PRIVATE ${CMAKE_SOURCE_DIR}/core/src)
target_link_libraries(hfx_povray PUBLIC hfx_core hfx_color)
target_compile_options(hfx_povray PRIVATE ${HFX_WARNINGS})

# The Blender add-on as an installable zip (build/hfx_blender.zip): the add-on's Python, the
# hfx Python package and libhfx with the hfx libraries it needs. Edit > Preferences > Add-ons
# > Install, or from the command line (docs/blender.md).
file(GLOB HFX_ADDON_SOURCES CONFIGURE_DEPENDS hfx_blender/*.py ${CMAKE_SOURCE_DIR}/python/hfx/*.py)
set(HFX_ADDON_ZIP ${CMAKE_BINARY_DIR}/hfx_blender.zip)
add_custom_command(
  OUTPUT ${HFX_ADDON_ZIP}
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/make_zip.py ${HFX_ADDON_ZIP}
          ${CMAKE_CURRENT_SOURCE_DIR}/hfx_blender ${CMAKE_SOURCE_DIR}/python/hfx $<TARGET_FILE:hfx>
  DEPENDS hfx ${HFX_ADDON_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/make_zip.py
  COMMENT "Packing the Blender add-on (hfx_blender.zip)")
add_custom_target(blender_addon ALL DEPENDS ${HFX_ADDON_ZIP})

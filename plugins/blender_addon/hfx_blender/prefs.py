"""Add-on preferences: where bakes are cached, how many threads they use, which OCIO config
turns the model's colours into Blender's scene-linear space."""
import os
import tempfile

import bpy

ADDON = __package__


def blender_ocio_config():
    """Blender's own OCIO config (its colour management), as Blender finds it."""
    for kind in ('LOCAL', 'SYSTEM'):
        base = bpy.utils.resource_path(kind)
        path = os.path.join(base, 'datafiles', 'colormanagement', 'config.ocio')
        if os.path.exists(path):
            return path
    for path in ('/usr/share/blender/datafiles/colormanagement/config.ocio',):
        if os.path.exists(path):
            return path
    return ''


class HFX_AddonPreferences(bpy.types.AddonPreferences):
    bl_idname = ADDON

    cache_dir: bpy.props.StringProperty(
        name="Cache Folder", subtype='DIR_PATH', default="",
        description="Where bakes are written (named by their content); empty: a folder in the system's temporary "
                    "folder")
    threads: bpy.props.IntProperty(name="Threads", default=0, min=0, max=1024,
                                   description="Threads of a bake; 0: all cores")
    ocio_config: bpy.props.StringProperty(
        name="OCIO Config", subtype='FILE_PATH', default="",
        description="The OpenColorIO config whose spaces the models' colours are converted with; empty: Blender's own")

    def draw(self, context):
        col = self.layout.column()
        col.prop(self, "cache_dir")
        col.prop(self, "threads")
        col.prop(self, "ocio_config")
        col.label(text="Colours: " + (self.ocio_config or blender_ocio_config() or "no config found"))


def get(context=None):
    context = context or bpy.context
    addon = context.preferences.addons.get(ADDON)
    return addon.preferences if addon else None


def cache_dir(context=None):
    p = get(context)
    d = bpy.path.abspath(p.cache_dir) if p and p.cache_dir else os.path.join(tempfile.gettempdir(), 'hfx-blender')
    os.makedirs(d, exist_ok=True)
    return d


def threads(context=None):
    p = get(context)
    return p.threads if p else 0


def ocio_config(context=None):
    p = get(context)
    return bpy.path.abspath(p.ocio_config) if p and p.ocio_config else blender_ocio_config()


def register():
    bpy.utils.register_class(HFX_AddonPreferences)


def unregister():
    bpy.utils.unregister_class(HFX_AddonPreferences)

"""HyperFun models as live Blender objects: hfx's Blender add-on.

A model (a .hf file or a Blender text block), one of its objects and its a[] parameters live
on a Blender object; the add-on bakes it through the hfx Python package (bundled in this
add-on with libhfx) into an OpenVDB volume with a Principled Volume material, or a mesh
with a colour attribute, and bakes again when a parameter changes or the frame does (a[] can
be keyframed; time-dependent models follow the timeline). See docs/blender.md.
"""
bl_info = {
    "name": "HyperFun (hfx)",
    "author": "hfx developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "File > Import > HyperFun (.hf); Add > HyperFun Model; Properties > Object > HyperFun",
    "description": "Constructive hypervolume models (HyperFun) as live volumes and textured meshes",
    "category": "Import-Export",
}

import os
import sys

# The bundled hfx package (hfx_blender/hfx, with hfx/_lib/libhfx.so): importable as `hfx`.
_here = os.path.dirname(os.path.abspath(__file__))
if _here not in sys.path:
    sys.path.insert(0, _here)

from . import prefs, props, engine, ops, ui  # noqa: E402

_modules = (prefs, props, ops, ui)


def register():
    for m in _modules:
        m.register()
    engine.register_handlers()


def unregister():
    engine.unregister_handlers()
    for m in reversed(_modules):
        m.unregister()

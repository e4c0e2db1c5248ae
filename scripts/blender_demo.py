"""The demo's Blender step: the add-on (build/hfx_blender.zip) imports a bundled model as a
textured surface and Cycles renders it headless.

    blender -b --factory-startup --python scripts/blender_demo.py -- ZIP MODEL OUT.png

Run by scripts/demo.sh with BLENDER_USER_CONFIG/BLENDER_USER_SCRIPTS in a temporary folder."""
import math
import sys

import bpy

zip_path, model, out = sys.argv[sys.argv.index('--') + 1:][:3]
bpy.ops.preferences.addon_install(filepath=zip_path, overwrite=True)
bpy.ops.preferences.addon_enable(module='hfx_blender')
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.preferences.addon_enable(module='hfx_blender')
bpy.ops.import_scene.hyperfun(filepath=model, output='SURFACE', resolution=160)
obj = bpy.context.view_layer.objects.active
lo = [min(v.co[k] for v in obj.data.vertices) for k in range(3)]
hi = [max(v.co[k] for v in obj.data.vertices) for k in range(3)]
centre = [(a + b) / 2 for a, b in zip(lo, hi)]
size = max(b - a for a, b in zip(lo, hi))
scene = bpy.context.scene
cam = bpy.data.objects.new('camera', bpy.data.cameras.new('camera'))
scene.collection.objects.link(cam)
scene.camera = cam
cam.location = (centre[0] + 1.1 * size, centre[1] - 1.3 * size, centre[2] + 0.9 * size)
direction = [c - l for c, l in zip(centre, cam.location)]
cam.rotation_euler = (math.atan2(math.hypot(direction[0], direction[1]), -direction[2]), 0,
                      math.atan2(direction[1], direction[0]) - math.pi / 2)
cam.data.lens = 40
sun = bpy.data.objects.new('sun', bpy.data.lights.new('sun', 'SUN'))
sun.data.energy = 3
sun.rotation_euler = (0.7, 0.2, 0.6)
scene.collection.objects.link(sun)
scene.world = bpy.data.worlds.new('sky')
scene.world.use_nodes = True
scene.world.node_tree.nodes['Background'].inputs['Strength'].default_value = 0.6
scene.render.engine = 'CYCLES'
scene.cycles.device = 'CPU'
scene.cycles.samples = 16
scene.cycles.use_denoising = False
scene.render.resolution_x, scene.render.resolution_y = 320, 240
scene.render.filepath = out
bpy.ops.render.render(write_still=True)
print(f'blender_demo: {obj.name}, {len(obj.data.vertices)} vertices -> {out}')

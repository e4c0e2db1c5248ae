# Renders a coloured PLY or OBJ (from hfx mesh / hfx paint) with Blender's Workbench engine,
# showing its vertex colours; for docs/images. Headless:
#   blender -b --factory-startup --python scripts/render_mesh.py -- MESH OUT.png [WIDTH HEIGHT]
import math
import sys

import bpy
from mathutils import Vector

args = sys.argv[sys.argv.index('--') + 1:]
mesh_path, out_path = args[0], args[1]
width, height = (int(args[2]), int(args[3])) if len(args) >= 4 else (480, 360)

bpy.ops.wm.read_factory_settings(use_empty=True)
if mesh_path.endswith('.ply'):
    bpy.ops.import_mesh.ply(filepath=mesh_path)
else:
    bpy.ops.wm.obj_import(filepath=mesh_path)
obj = bpy.context.selected_objects[0]
bpy.ops.object.shade_smooth()

# Frame the object: a camera looking at its bounding box from the front, a little above.
corners = [obj.matrix_world @ Vector(c) for c in obj.bound_box]
lo = Vector([min(c[i] for c in corners) for i in range(3)])
hi = Vector([max(c[i] for c in corners) for i in range(3)])
centre, size = (lo + hi) / 2, (hi - lo).length
cam_data = bpy.data.cameras.new('camera')
cam_data.lens = 50
cam = bpy.data.objects.new('camera', cam_data)
bpy.context.scene.collection.objects.link(cam)
direction = Vector((0.55, -1.0, 0.45)).normalized()
cam.location = centre + direction * size * 1.7
cam.rotation_euler = (centre - cam.location).to_track_quat('-Z', 'Y').to_euler()
scene = bpy.context.scene
scene.camera = cam

scene.render.engine = 'BLENDER_WORKBENCH'
shading = scene.display.shading
shading.light = 'STUDIO'
shading.color_type = 'VERTEX'
shading.show_shadows = False
scene.display_settings.display_device = 'sRGB'
scene.view_settings.view_transform = 'Standard'
scene.render.resolution_x, scene.render.resolution_y = width, height
scene.render.film_transparent = False
scene.world = bpy.data.worlds.new('world')
scene.world.color = (0.9, 0.9, 0.92)
scene.render.filepath = out_path
bpy.ops.render.render(write_still=True)

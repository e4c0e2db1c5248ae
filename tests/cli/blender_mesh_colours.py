# Run inside Blender (blender -b --factory-startup --python THIS -- MESH OUT): imports a PLY
# or OBJ the way a user does and writes, for every vertex, its position and the colour
# Blender shows (scene-linear floats, after Blender's own decoding of the file's sRGB).
import sys

import bpy

mesh_path, out_path = sys.argv[sys.argv.index('--') + 1:][:2]
if mesh_path.endswith('.ply'):
    bpy.ops.import_mesh.ply(filepath=mesh_path)
else:
    bpy.ops.wm.obj_import(filepath=mesh_path)
obj = bpy.context.selected_objects[0]
me = obj.data
attr = me.color_attributes[0]
colour = {}
if attr.domain == 'CORNER':
    for loop in me.loops:
        colour[loop.vertex_index] = tuple(attr.data[loop.index].color)[:3]
else:
    for v in me.vertices:
        colour[v.index] = tuple(attr.data[v.index].color)[:3]
# Positions in the file's frame (the OBJ importer's axis change is in the object's matrix);
# Blender may drop vertices that no face uses, so the test matches vertices by position.
with open(out_path, 'w') as out:
    for v in me.vertices:
        c = colour.get(v.index, (float('nan'),) * 3)
        out.write(f'{v.co.x} {v.co.y} {v.co.z} {c[0]} {c[1]} {c[2]}\n')

"""The HyperFun panel in the object properties: the model, its parameters, the bake."""
import bpy

from . import engine


class HFX_PT_object(bpy.types.Panel):
    bl_label = "HyperFun"
    bl_space_type = 'PROPERTIES'
    bl_region_type = 'WINDOW'
    bl_context = "object"

    @classmethod
    def poll(cls, context):
        return context.object is not None and context.object.hfx.enabled

    def draw(self, context):
        s = context.object.hfx
        layout = self.layout
        layout.prop(s, "source", expand=True)
        layout.prop(s, "filepath" if s.source == 'FILE' else "text")
        layout.prop(s, "object_name")
        try:
            info = engine.object_info(s)[1]
        except engine.SourceError as e:
            layout.label(text=str(e).splitlines()[0], icon='ERROR')
            info = None
        if info is not None:
            layout.label(text=f"{info.name}(x[{info.x_dim}], a[{info.a_dim}], s[{info.s_dim}])")
        col = layout.column(align=True)
        for i, v in enumerate(s.a):
            col.prop(v, "value", text=f"a[{i + 1}]")
        if info is not None and info.x_dim >= 4:
            box = layout.box()
            box.prop(s, "time_mode")
            if s.time_mode == 'FRAME':
                row = box.row(align=True)
                row.prop(s, "time_start")
                row.prop(s, "time_step")
            else:
                box.prop(s, "time_value")
            for i, v in enumerate(s.extra):
                box.prop(v, "value", text=f"x[{i + 5}]")
        layout.prop(s, "auto_bounds")
        if not s.auto_bounds:
            row = layout.row()
            row.prop(s, "box_min")
            row.prop(s, "box_max")
        row = layout.row(align=True)
        row.prop(s, "resolution")
        row.prop(s, "preview_resolution")
        row = layout.row()
        row.prop(s, "use_color")
        if s.use_color:
            row.prop(s, "color_attrs", text="")
        layout.prop(s, "colorspace")
        row = layout.row()
        row.operator("object.hyperfun_rebake", icon='FILE_REFRESH')
        if engine.jobs:
            row.operator("object.hyperfun_cancel", icon='CANCEL')
        if s.status:
            layout.label(text=s.status)


def register():
    bpy.utils.register_class(HFX_PT_object)


def unregister():
    bpy.utils.unregister_class(HFX_PT_object)

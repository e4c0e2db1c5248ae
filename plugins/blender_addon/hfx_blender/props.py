"""What the add-on stores on a Blender object: the model, its object, a[] and how to bake it.
Every change asks for a new bake (engine.request); a[] values can be keyframed."""
import bpy


def _changed(self, context):
    from . import engine
    owner = self.id_data
    if isinstance(owner, bpy.types.Object) and owner.hfx.enabled:
        engine.request(owner)


class HFX_Value(bpy.types.PropertyGroup):
    value: bpy.props.FloatProperty(name="Value", default=0.0, update=_changed)


class HFX_ObjectSettings(bpy.types.PropertyGroup):
    enabled: bpy.props.BoolProperty(name="HyperFun", default=False)
    source: bpy.props.EnumProperty(
        name="Source", items=[('FILE', "File", "A .hf file"), ('TEXT', "Text", "A text block of this .blend file")],
        default='FILE', update=_changed)
    filepath: bpy.props.StringProperty(name="Model", subtype='FILE_PATH', update=_changed)
    text: bpy.props.PointerProperty(name="Text", type=bpy.types.Text, update=_changed)
    object_name: bpy.props.StringProperty(name="Object", description="The model's object (empty: my_model, else the "
                                          "first)", update=_changed)
    a: bpy.props.CollectionProperty(type=HFX_Value, name="a[]")
    extra: bpy.props.CollectionProperty(type=HFX_Value, name="x[5..]")
    time_mode: bpy.props.EnumProperty(
        name="Time", items=[('FRAME', "Timeline", "x[4] follows the frame: start + (frame - scene start) * step"),
                            ('FIXED', "Fixed", "x[4] keeps one value")], default='FRAME', update=_changed)
    time_start: bpy.props.FloatProperty(name="Start", default=0.0, update=_changed)
    time_step: bpy.props.FloatProperty(name="Per Frame", default=0.04, update=_changed)
    time_value: bpy.props.FloatProperty(name="x[4]", default=0.0, update=_changed)
    output: bpy.props.EnumProperty(
        name="Output", items=[('VOLUME', "Volume", "A baked OpenVDB volume with a Principled Volume material"),
                              ('SURFACE', "Surface", "A mesh of the surface with a colour attribute")],
        default='VOLUME')
    auto_bounds: bpy.props.BoolProperty(name="Automatic Bounds", default=True, update=_changed)
    box_min: bpy.props.FloatVectorProperty(name="Min", size=3, default=(-1, -1, -1), update=_changed)
    box_max: bpy.props.FloatVectorProperty(name="Max", size=3, default=(1, 1, 1), update=_changed)
    resolution: bpy.props.IntProperty(name="Resolution", default=128, min=8, max=4096, update=_changed,
                                      description="Voxels along the box's longest side")
    preview_resolution: bpy.props.IntProperty(name="Preview", default=48, min=8, max=1024,
                                              description="The quick bake shown first while editing")
    use_color: bpy.props.BoolProperty(name="Colour", default=True, update=_changed)
    color_attrs: bpy.props.IntVectorProperty(name="Colour s[]", size=3, default=(1, 2, 3), min=1, update=_changed)
    colorspace: bpy.props.StringProperty(name="Colour Space", default="", update=_changed,
                                         description="The space the model's colours are authored in (empty: its "
                                                     "'-- colorspace:' line, else sRGB)")
    status: bpy.props.StringProperty(name="Status", default="")
    baked_key: bpy.props.StringProperty(default="")


classes = (HFX_Value, HFX_ObjectSettings)


def register():
    for c in classes:
        bpy.utils.register_class(c)
    bpy.types.Object.hfx = bpy.props.PointerProperty(type=HFX_ObjectSettings)


def unregister():
    del bpy.types.Object.hfx
    for c in reversed(classes):
        bpy.utils.unregister_class(c)

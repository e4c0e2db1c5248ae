// The drilled block (examples/drilled_block.hf) as a POV-Ray isosurface from SDL functions:
// POV-Ray evaluates the model itself. Include: examples/povray/render.sh.
#version 3.7;
global_settings { assumed_gamma 1 }
#include "drilled_block.inc"
camera { location <3.2, -4.2, 3.4> sky z look_at <0, 0, 0.25> angle 38 right -x*image_width/image_height }
light_source { <6, -4, 9> rgb 1 }
light_source { <-6, -8, 2> rgb 0.35 shadowless }
background { rgb <0.93, 0.94, 0.96> }
object { Block_Isosurface() texture { pigment { rgb <0.84, 0.59, 0.28> } finish { specular 0.3 diffuse 0.75 ambient 0.05 } } }
plane { z, -1.01 pigment { rgb 0.8 } }

// The paper's Fig. 8: a textured superellipsoid, torus and soft object
// (examples/paper_fig8_textured_union.hf). hfA_NoiseP has no SDL form, so `hfx pov` bakes
// F and the colour to df3 files (auto mode); colours are converted by OCIO while baking.
#version 3.7;
global_settings { assumed_gamma 1 }
#include "paper_fig8.inc"
camera { location <1.5, -30, 14> sky z look_at <1.5, 0, 0.5> angle 44 right -x*image_width/image_height }
light_source { <10, -25, 30> rgb 1 }
light_source { <-20, -10, 5> rgb 0.3 shadowless }
background { rgb <0.93, 0.94, 0.96> }
object { Fig8_Isosurface() Fig8_Texture() }

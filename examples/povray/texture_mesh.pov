// A model's attributes as a pigment on objects that are not the model: a POV-Ray sphere and
// a mesh2 (BRep objects, as in the paper's Fig. 9), in model coordinates. The colour is
// Fig. 7's (SDL functions, defined everywhere) at time clock and x5 = x6 = 0.
#version 3.7;
global_settings { assumed_gamma 1 }
#include "paper_fig7.inc"
camera { location <0, -9, 5> sky z look_at <0, 0, 0> angle 40 right -x*image_width/image_height }
light_source { <4, -9, 12> rgb 1 }
background { rgb <0.93, 0.94, 0.96> }
sphere { <-1.3, 0, 0>, 1.2 texture { Fig7_Pigment() finish { ambient 0.1 diffuse 0.8 } } }
// An octahedron as a mesh2.
mesh2 {
  vertex_vectors { 6, <2.6,0,0>, <0.4,0,0>, <1.5,1.1,0>, <1.5,-1.1,0>, <1.5,0,1.1>, <1.5,0,-1.1> }
  face_indices { 8, <0,2,4>, <2,1,4>, <1,3,4>, <3,0,4>, <2,0,5>, <1,2,5>, <3,1,5>, <0,3,5> }
  texture { Fig7_Pigment() finish { ambient 0.1 diffuse 0.8 } }
}

// The paper's Figs. 6/7: the animated spreadsheet of a 6-D model
// (examples/paper_fig7_star6d.hf): a 3 x 3 grid of stars, x5 from 0 to 1 along each row,
// x6 from 0 to 1 down the columns, x4 (time) = clock. SDL functions: POV-Ray evaluates the
// 6-D model and its colour and opacity (transmit) at every cell.
// Animate: povray +KI0 +KF2 +KFF24 paper_fig7_spreadsheet.pov
#version 3.7;
global_settings { assumed_gamma 1 }
#include "paper_fig7.inc"
camera { location <0, 0, -24> look_at <0, 0, 0> angle 40 }
light_source { <-10, 12, -30> rgb 1 }
background { rgb <0.12, 0.13, 0.16> }
object { Fig7_Spreadsheet(3, 3, 0, 1, 0, 1, <5.2, 5.2, 0>) }

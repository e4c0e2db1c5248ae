#!/bin/bash
# SDL and df3 renders by POV-Ray agree with hfx's own silhouette (IoU >= 0.97) for corpus and
# example models, with no POV-Ray warning at all (max_gradient ones included). The views
# look down z; these models' steepest surface parts face the camera, so POV-Ray's own
# max_gradient estimate meets hfx's (see docs/povray.md for models where it does not).
. "$(dirname "$0")/lib_pov.bash"
EX=$SRC/examples
povcheck "$EX/sphere_to_torus.hf" torus_sdl --mode sdl --expect-mode sdl --hfx-arg=--at --hfx-arg=4=0.7 --t 0.7
povcheck "$EX/sphere_to_torus.hf" torus_df3 --mode df3 --expect-mode df3 --hfx-arg=--at --hfx-arg=4=0.7 --t 0.7 --hfx-arg=--res --hfx-arg=96
povcheck "$EX/paper_fig8_textured_union.hf" fig8_auto --mode auto --expect-mode df3 --hfx-arg=--res --hfx-arg=128
C=$SHARED/corpus/models
if [ -d "$C" ]; then
  for m in bench_s1_sphere bench_s2_csg bench_s3_blend doc_gallery_infinity_yoshida hfa_applet_default_torus_piriform; do
    povcheck "$C/$m.hf" "${m}_sdl" --mode sdl --expect-mode sdl --size 64
  done
  povcheck "$C/doc_sample_superell_torus_soft.hf" soft_sdl --mode sdl --size 64
  povcheck "$C/bench_s3_blend.hf" blend_df3 --mode df3 --size 64 --hfx-arg=--res --hfx-arg=96
  povcheck "$C/bench_s2_csg.hf" csg_df3 --mode df3 --size 64 --hfx-arg=--res --hfx-arg=96
else
  echo "note: $C is absent; corpus renders skipped"
fi
finish

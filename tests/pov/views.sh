#!/bin/bash
# Isosurfaces in boxes larger than the object (1.2x and 2x its bounds), where an ordinary
# FRep function is steeper than at its surface, seen from the six axis directions and two
# oblique ones: POV-Ray's silhouette (SDL and df3) must be hfx's own (povviews.py: at most 2%
# of hfx's pixels missed, IoU >= 0.95) and POV-Ray must not warn of holes.
. "$(dirname "$0")/lib_pov.bash"
EX=$SRC/examples
views() {  # MODEL NAME ARGS...
  local model=$1 name=$2
  shift 2
  if ! "$PY" "$SRC/tests/pov/povviews.py" "$HFX" "$MASK" "$model" "$T/$name" "$@" >"$T/$name.log" 2>&1; then
    fail "$name: $(grep -E 'FAIL|said|differ|failed' "$T/$name.log" | head -4 | tr '\n' ' ')"
  else
    grep -c 'iou=' "$T/$name.log" | sed "s/^/$name: views passed: /"
  fi
}
# The sphere of issue reports: hfSphere is R^2 - r^2, twice as steep at r = 2 as at r = 1.
cat >"$T/colorsphere.hf" <<'HF'
my_model(x[3], a[1], s[3])
{
  array c[3];
  c = [0, 0, 0];
  s[1] = 0.5 + 0.5*x[1]; s[2] = 0.5 + 0.5*x[2]; s[3] = 0.5;
  my_model = hfSphere(x, c, 1);
}
HF
for scale in 1.2 2; do
  for mode in sdl df3; do
    views "$T/colorsphere.hf" "colorsphere_${mode}_$scale" --mode $mode --scale $scale
    views "$EX/sphere_to_torus.hf" "torus4d_${mode}_$scale" --mode $mode --scale $scale --t 0.7
  done
  views "$EX/blended_dumbbell.hf" "dumbbell_sdl_$scale" --mode sdl --scale $scale
done
# df3 resolves what its grid does: in the 2x box (cells of 0.053) the fillet's rim beyond
# the slab, a sliver thinner than a cell seen edge-on along x, is lost; 1.2x keeps it.
views "$EX/blended_dumbbell.hf" dumbbell_df3_1.2 --mode df3 --scale 1.2
C=$SHARED/corpus/models
if [ -d "$C" ]; then
  for scale in 1.2 2; do
    for m in bench_s2_csg bench_s3_blend doc_sample_superell_torus_soft hfa_applet_default_torus_piriform; do
      views "$C/$m.hf" "${m}_sdl_$scale" --mode sdl --scale $scale
    done
    for m in bench_s1_sphere doc_gallery_infinity_yoshida; do
      views "$C/$m.hf" "${m}_df3_$scale" --mode df3 --scale $scale --hfx-arg=--res --hfx-arg=96
    done
  done
else
  echo "note: $C is absent; corpus models skipped"
fi
finish

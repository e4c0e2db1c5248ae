#!/usr/bin/python3
"""An include's isosurface seen from every side: hfx pov -> one POV-Ray animation -> checks.

  povviews.py HFX MASKTOOL MODEL WORKDIR --mode sdl|df3 --scale S [--size N] [--t T]
              [--a A] [--hfx-arg ARG ...]

Finds the object's box (the include hfx writes without --bbox), writes WORKDIR/m.inc for
that box scaled by S about its centre (S > 1: a box larger than the object, where F of an
ordinary FRep function is steeper than at the surface), and renders the isosurface white on
black with orthographic cameras looking along the six axis directions and two oblique ones
(one POV-Ray run, a frame per view). Each frame's silhouette is compared with
hfx_pov_mask's for the same camera: the pixels hfx sees inside that POV-Ray misses (holes)
must be at most --max-missed of them, and the IoU at least --min-iou. POV-Ray's "may
contain holes" warning fails the check; its "faster rendering" suggestion does not (it
measures only along the rays of one view, docs/povray.md).
"""
import argparse
import math
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from povcmp import read_pnm  # noqa: E402

VIEWS = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1), (1, 1, 1), (-1, 2, -3)]


def unit(v):
    n = math.sqrt(sum(c * c for c in v))
    return [c / n for c in v]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def box_of(text):
    def vec(name):
        body = re.search(r'#declare M_%s = <([^>]*)>' % name, text).group(1)
        return [float(v) for v in body.replace('(', '').replace(')', '').split(',')]
    return vec('Lo'), vec('Hi')


def camera(lo, hi, d):
    """C, R, U, D of an orthographic camera looking along d at the box, square image."""
    d = unit(d)
    up = [0, 0, 1] if abs(d[1]) > 0.9 else [0, 1, 0]
    r = unit(cross(up, d))
    u = cross(d, r)
    c = [(lo[k] + hi[k]) / 2 for k in range(3)]
    half = [(hi[k] - lo[k]) / 2 for k in range(3)]
    extent = max(sum(abs(e[k]) * half[k] for k in range(3)) for e in (r, u))
    side = 2 * extent * 1.04
    dist = 2 * math.sqrt(sum(hk * hk for hk in half)) + 1
    loc = [c[k] - dist * d[k] for k in range(3)]
    return loc, [side * x for x in r], [side * x for x in u], d


def vec(v):
    return '<' + ','.join(repr(float(x)) for x in v) + '>'


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('hfx')
    ap.add_argument('mask')
    ap.add_argument('model')
    ap.add_argument('work')
    ap.add_argument('--mode', required=True)
    ap.add_argument('--scale', type=float, required=True)
    ap.add_argument('--size', type=int, default=48)
    ap.add_argument('--t', type=float)
    ap.add_argument('--a')
    ap.add_argument('--min-iou', type=float, default=0.95)
    ap.add_argument('--max-missed', type=float, default=0.02)
    ap.add_argument('--hfx-arg', action='append', default=[])
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    inc = os.path.join(a.work, 'm.inc')
    common = ['--name', 'M'] + (['--a', a.a] if a.a else []) + (['--at', f'4={a.t}'] if a.t is not None else [])
    p = subprocess.run([a.hfx, 'pov', a.model, '-o', os.path.join(a.work, 'bounds.inc'), '--mode', 'sdl',
                        '--gradient-res', '8'] + common, capture_output=True, text=True)
    if p.returncode:
        sys.exit(f'hfx pov (bounds) failed ({p.returncode}): {p.stderr}')
    lo, hi = box_of(open(os.path.join(a.work, 'bounds.inc')).read())
    c = [(lo[k] + hi[k]) / 2 for k in range(3)]
    lo = [c[k] + (lo[k] - c[k]) * a.scale for k in range(3)]
    hi = [c[k] + (hi[k] - c[k]) * a.scale for k in range(3)]
    bbox = ','.join(repr(v) for v in lo + hi)
    p = subprocess.run([a.hfx, 'pov', a.model, '-o', inc, '--mode', a.mode, '--bbox', bbox] + common + a.hfx_arg,
                       capture_output=True, text=True)
    if p.returncode:
        sys.exit(f'hfx pov failed ({p.returncode}): {p.stderr}')
    sys.stderr.write(p.stderr)
    cams = [camera(lo, hi, d) for d in VIEWS]
    scene = os.path.join(a.work, 'views.pov')
    with open(scene, 'w') as f:
        f.write('#version 3.7;\nglobal_settings { assumed_gamma 1 ambient_light 1 }\n#include "m.inc"\n')
        f.write('background { rgb 0 }\n#switch (frame_number)\n')
        for i, (C, R, U, D) in enumerate(cams):
            f.write(f'  #case ({i + 1}) camera {{ orthographic location {vec(C)} right {vec(R)} up {vec(U)} '
                    f'direction {vec(D)} }} #break\n')
        f.write('#end\nobject { M_Isosurface() pigment { rgb 1 } finish { ambient 1 diffuse 0 } }\n')
    n = a.size
    pov = ['povray', f'+W{n}', f'+H{n}', '-D', '+FP', '+Oview.ppm', '-V', 'Work_Threads=2',
           f'+KFI1', f'+KFF{len(cams)}', 'views.pov']
    if a.t is not None:  # the include's functions read the time from clock, the same in every frame
        pov[-1:-1] = [f'+KI{a.t}', f'+KF{a.t}']
    r = subprocess.run(pov, cwd=a.work, capture_output=True, text=True)
    log = r.stdout + r.stderr
    if r.returncode != 0:
        sys.exit(f'povray failed ({r.returncode}):\n{log[-3000:]}')
    holes = [l for l in log.splitlines() if re.search(r'holes|Error', l) and 'Error Stream' not in l]
    label = f'{os.path.basename(a.model)} {a.mode} x{a.scale}'
    failed = []
    for i, (C, R, U, D) in enumerate(cams):
        mask_pgm = os.path.join(a.work, f'mask{i + 1}.pgm')
        box = f'{lo[0]},{hi[0]},{lo[1]},{hi[1]},{lo[2]},{hi[2]}'
        cmd = [a.mask, a.model, box, str(n), str(n), mask_pgm]
        if a.t is not None:
            cmd.append(str(a.t))
        cmd += ['--camera'] + [','.join(repr(float(x)) for x in v) for v in (C, R, U, D)]
        if a.a:
            cmd += ['--a', a.a]
        subprocess.run(cmd, check=True)
        img = read_pnm(os.path.join(a.work, f'view{i + 1}.ppm')).mean(axis=2) > 0.5
        m = read_pnm(mask_pgm)[:, :, 0] > 0.5
        inter, union = (img & m).sum(), (img | m).sum()
        iou = inter / union if union else 1.0
        missed = (m & ~img).sum() / max(1, m.sum())
        ok = m.sum() > 0 and iou >= a.min_iou and missed <= a.max_missed
        print(f'{label} view {VIEWS[i]}: iou={iou:.4f} missed={missed:.4f} pov={img.sum()} hfx={m.sum()}'
              + ('' if ok else '  <-- FAIL'))
        if not ok:
            failed.append(str(VIEWS[i]))
    if holes:
        print('POV-Ray said:\n  ' + '\n  '.join(holes))
        sys.exit(1)
    if failed:
        sys.exit(f'{label}: silhouettes differ in views {", ".join(failed)}')


main()

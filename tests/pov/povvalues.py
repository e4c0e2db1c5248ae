#!/usr/bin/python3
"""F and s[] through POV-Ray's function VM against `hfx eval` (the reference evaluator).

  povvalues.py HFX MODEL WORKDIR [hfx pov args...]

Writes WORKDIR/v.inc with `hfx pov --mode sdl --name V`, a scene that prints V_FValue, V_F
and V_s1.. at fixed points with #debug (17 digits), and compares: V_FValue = -F, V_F = -F
clamped to +-V_Band (the isosurface's function) and V_sk = s[k] to 1e-9 (relative, for
values above 1); a point where hfx reports a runtime error must read F = 1 (outside; V_F
min(1, V_Band)) and s = 0 in POV-Ray.
"""
import os
import re
import subprocess
import sys

hfx, model, work = sys.argv[1:4]
extra = sys.argv[4:]
os.makedirs(work, exist_ok=True)
p = subprocess.run([hfx, 'pov', model, '-o', os.path.join(work, 'v.inc'), '--name', 'V', '--mode', 'sdl'] + extra,
                   capture_output=True, text=True)
if p.returncode:
    sys.exit('hfx pov: ' + p.stderr)
info = subprocess.run([hfx, 'info', model], capture_output=True, text=True).stdout
m = re.search(r'x_dim=(\d+) a_dim=(\d+) s_dim=(\d+)', info)
xd, sd = int(m.group(1)), int(m.group(3))
a_args = [x for i, x in enumerate(extra) if i > 0 and extra[i - 1] == '--a']
base = [(0.1, 0.2, 0.3), (0.5, -0.2, 0.1), (-0.7, 0.4, -0.25), (0.0, 0.0, 0.0), (1.3, -0.9, 0.6), (0.31, 0.77, -0.52)]
pts = [list(b) + [0.3 + 0.1 * k for k in range(xd - 3)] for b in base]
pts = [q[:max(xd, 3)] for q in pts]
ev = subprocess.run([hfx, 'eval', model, '--points', '-'] + (['--a', a_args[0]] if a_args else []),
                    input=''.join(' '.join(repr(v) for v in q[:xd]) + '\n' for q in pts), capture_output=True, text=True)
lines = [l for l in ev.stdout.splitlines() if l.strip()]
if len(lines) != len(pts):
    sys.exit('hfx eval: ' + ev.stdout + ev.stderr)
names = ['V_FValue', 'V_F', 'V_Band'] + [f'V_s{k + 1}' for k in range(sd)]
calls = lambda args: [n if n == 'V_Band' else f'{n}({args})' for n in names]  # noqa: E731 (V_Band is a float)
with open(os.path.join(work, 'v.pov'), 'w') as f:
    f.write('#version 3.7;\nglobal_settings { assumed_gamma 1 }\n#include "v.inc"\n')
    for q in pts:
        args = ','.join(repr(v) for v in (q + [0, 0, 0])[:max(xd, 3)])
        f.write('#debug concat("VAL"' + ''.join(f', " ", str({c},0,17)' for c in calls(args)) + ', "\\n")\n')
r = subprocess.run(['povray', '+W8', '+H8', '-D', '-F', '-V', 'v.pov'], cwd=work, capture_output=True, text=True)
log = r.stdout + r.stderr
got = [l.split()[1:] for l in log.splitlines() if l.startswith('VAL')]
if r.returncode or len(got) != len(pts):
    sys.exit('povray: ' + log[-2000:])
bad = [l for l in log.splitlines() if re.search(r'Warning|Error', l) and 'Stream' not in l and 'No objects' not in l]
if bad:
    sys.exit('POV-Ray warned: ' + ' '.join(bad[:4]))
worst = 0.0
for q, line, g in zip(pts, lines, got):
    g = [float(v) for v in g]
    band = g[2]
    if not band > 0:
        sys.exit(f'V_Band is {band}, not a positive number')
    if line.startswith('error'):
        want = [1.0, min(1.0, band), band] + [0.0] * sd
    else:
        vals = [float(v) for v in line.split()]
        want = [-vals[0], max(-band, min(band, -vals[0])), band] + vals[1:1 + sd]
    for w, v in zip(want, g):
        err = abs(w - v) / max(1.0, abs(w))
        worst = max(worst, err)
        if err > 1e-9:
            sys.exit(f'{os.path.basename(model)} at {q}: POV-Ray {g} vs hfx {want}')
print(f'{os.path.basename(model)}: {len(pts)} points, F and {sd} attributes agree (worst {worst:.1e})')

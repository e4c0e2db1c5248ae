#!/usr/bin/python3
"""Image checks for the POV-Ray tests (PPM/PGM are read by hand: no PIL here).

  povcmp.py iou RENDER.ppm MASK.pgm MIN      silhouette IoU (render: bright = inside) >= MIN
  povcmp.py pixel RENDER.ppm X Y R G B TOL   pixel (X, Y from the top-left) within TOL of R G B (0..1)
"""
import sys

import numpy as np


def read_pnm(path):
    data = open(path, 'rb').read()
    fields, pos = [], 0
    while len(fields) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b'#':
            pos = data.index(b'\n', pos) + 1
            continue
        end = pos
        while not data[end:end + 1].isspace():
            end += 1
        fields.append(data[pos:end])
        pos = end
    pos += 1
    kind, w, h, maxv = fields[0], int(fields[1]), int(fields[2]), int(fields[3])
    ch = 3 if kind == b'P6' else 1
    dt = np.dtype('>u2') if maxv > 255 else np.uint8
    img = np.frombuffer(data[pos:], dtype=dt, count=w * h * ch).reshape(h, w, ch)
    return img.astype(np.float64) / maxv


def main():
    cmd = sys.argv[1]
    if cmd == 'iou':
        r = read_pnm(sys.argv[2]).mean(axis=2) > 0.5
        m = read_pnm(sys.argv[3])[:, :, 0] > 0.5
        if r.shape != m.shape:
            sys.exit(f'size differs: {r.shape} vs {m.shape}')
        inter, union = np.logical_and(r, m).sum(), np.logical_or(r, m).sum()
        iou = inter / union if union else 1.0
        print(f'iou={iou:.4f} render={r.sum()} hfx={m.sum()}')
        if union == 0 or m.sum() == 0:
            sys.exit('empty silhouette')
        sys.exit(0 if iou >= float(sys.argv[4]) else 1)
    if cmd == 'pixel':
        img = read_pnm(sys.argv[2])
        x, y = int(sys.argv[3]), int(sys.argv[4])
        want = np.array([float(v) for v in sys.argv[5:8]])
        tol = float(sys.argv[8])
        got = img[y, x, :3]
        print(f'pixel {x},{y} = {got.round(4).tolist()} want {want.tolist()}')
        sys.exit(0 if np.abs(got - want).max() <= tol else 1)
    sys.exit('unknown command')


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Reads an `hfx vdb` output with pyopenvdb (python3-openvdb) and checks it.

check_vdb.py FILE [--grids a,b,c] [--meta key=value ...] [--points N --eval HFX MODEL [--at k=v,...]]

--grids     the grid names the file must hold (in any order)
--meta      metadata every grid must carry (key=value)
--eval      compares the level set's sign and the colour grid (written with the authored
            colours, --target-colorspace equal to --colorspace) at N active voxels well
            inside with `hfx eval` of MODEL at the voxels' world positions
Exits 0 when every check passes, 1 with a message otherwise. (Not a test itself: cli_vdb.sh
runs it with /usr/bin/python3, the interpreter that sees pyopenvdb.)
"""
import argparse
import math
import subprocess
import sys

import pyopenvdb as vdb


def fail(msg):
    print("check_vdb: " + msg, file=sys.stderr)
    sys.exit(1)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("file")
    ap.add_argument("--grids")
    ap.add_argument("--meta", action="append", default=[])
    ap.add_argument("--points", type=int, default=0)
    ap.add_argument("--eval", nargs=2, metavar=("HFX", "MODEL"))
    ap.add_argument("--at", default="")
    ap.add_argument("--color", default="color")
    args = ap.parse_args()

    grids, file_meta = vdb.readAll(args.file)
    names = [g.name for g in grids]
    if args.grids is not None and sorted(names) != sorted(args.grids.split(",")):
        fail(f"grids {names}, expected {args.grids.split(',')}")
    for g in grids:
        for kv in args.meta:
            key, value = kv.split("=", 1)
            if str(g.metadata.get(key)) != value:
                fail(f"grid {g.name}: metadata {key} = {g.metadata.get(key)!r}, expected {value!r}")
        # No NaN or infinity anywhere (active or not).
        for item in g.citerAllValues():
            v = item["value"]
            vals = v if isinstance(v, tuple) else (v,)
            if not all(math.isfinite(c) for c in vals):
                fail(f"grid {g.name}: non-finite value {v} at {item['min']}")
    by_name = {g.name: g for g in grids}
    surface = by_name.get("surface")
    if surface is not None:
        if surface.gridClass != vdb.GridClass.LEVEL_SET:
            fail(f"surface is a {surface.gridClass}, not a level set")
        if surface.activeVoxelCount() == 0:
            fail("surface has no active voxels")
    if "density" in by_name and by_name["density"].gridClass != vdb.GridClass.FOG_VOLUME:
        fail("density is not a fog volume")

    if args.eval:
        hfx, model = args.eval
        if surface is None or args.color not in by_name:
            fail("--eval needs the surface and colour grids")
        colour = by_name[args.color]
        h = surface.transform.voxelSize()[0]
        sacc = surface.getConstAccessor()
        cacc = colour.getConstAccessor()
        # Active voxels of the band more than a voxel inside: they carry their own point's colour.
        picked = []
        for item in colour.citerOnValues():
            if item["count"] != 1:
                continue
            ijk = item["min"]
            if sacc.getValue(ijk) < -1.2 * h:
                picked.append(ijk)
        if len(picked) < args.points:
            fail(f"only {len(picked)} voxels well inside, wanted {args.points}")
        step = max(1, len(picked) // max(1, args.points))
        picked = picked[::step][: args.points]
        extra = []
        if args.at:
            for kv in args.at.split(","):
                k, v = kv.split("=")
                extra.append((int(k), float(v)))
        lines = []
        for ijk in picked:
            p = list(surface.transform.indexToWorld(ijk))
            for k, v in sorted(extra):
                while len(p) < k - 1:
                    p.append(0.0)
                p.append(v)
            lines.append(" ".join(f"{c:.17g}" for c in p))
        out = subprocess.run([hfx, "eval", model, "--points", "-"], input="\n".join(lines) + "\n",
                             capture_output=True, text=True)
        if out.returncode != 0:
            fail(f"hfx eval failed: {out.stderr}")
        rows = out.stdout.strip().splitlines()
        if len(rows) != len(picked):
            fail(f"hfx eval gave {len(rows)} lines for {len(picked)} points")
        for ijk, row in zip(picked, rows):
            if row.startswith("error"):
                continue
            vals = [float(t) for t in row.split()]
            if not vals[0] > 0:
                fail(f"voxel {ijk} is inside the level set but F = {vals[0]}")
            got = cacc.getValue(ijk)
            for c in range(3):
                if abs(got[c] - vals[1 + c]) > 1e-4 * max(1.0, abs(vals[1 + c])):
                    fail(f"voxel {ijk}: colour {got}, hfx eval gives {vals[1:4]}")
    print(f"check_vdb: {args.file}: {', '.join(names)} ok")


main()

#!/usr/bin/python3
"""compare_vdb.py A.vdb B.vdb: exits 0 when the two files hold the same bake, read with
pyopenvdb: the same file metadata, the same grids in the same order, each with the same
type, class, transform, background, metadata, active voxel count, and every active value
(voxels and tiles) the same value and state in the other file, both ways. (Not a test itself:
cli_tiles.sh runs it with /usr/bin/python3.)"""
import sys

import pyopenvdb as vdb


def fail(msg):
    print("compare_vdb: " + msg, file=sys.stderr)
    sys.exit(1)


def active_items(grid):
    for item in grid.iterOnValues():
        yield item.min, item.max, item.value


def contained(a, b, what):
    acc = b.getConstAccessor()
    n = 0
    for lo, hi, value in active_items(a):
        corners = [lo, hi] if lo == hi else [lo, hi, tuple((l + h) // 2 for l, h in zip(lo, hi))]
        for c in corners:
            v, on = acc.probeValue(c)
            if not on or v != value:
                fail("%s: %s holds %r (active) in one file, %r (%s) in the other" %
                     (what, c, value, v, "active" if on else "inactive"))
            n += 1
    return n


def main():
    fa, fb = sys.argv[1], sys.argv[2]
    ga, ma = vdb.readAll(fa)
    gb, mb = vdb.readAll(fb)
    if ma != mb:
        fail("file metadata differ:\n  %s\n  %s" % (sorted(ma.items()), sorted(mb.items())))
    if [g.name for g in ga] != [g.name for g in gb]:
        fail("grids differ: %s vs %s" % ([g.name for g in ga], [g.name for g in gb]))
    for a, b in zip(ga, gb):
        what = a.name
        for attr in ("valueTypeName", "gridClass", "background"):
            if getattr(a, attr) != getattr(b, attr):
                fail("%s: %s %r vs %r" % (what, attr, getattr(a, attr), getattr(b, attr)))
        if a.transform.indexToWorld((1, 2, 3)) != b.transform.indexToWorld((1, 2, 3)) or \
                a.transform.voxelSize() != b.transform.voxelSize():
            fail(what + ": transforms differ")
        # file_mem_bytes is the tree's memory when written: a uniform leaf and a tile of the
        # same voxels differ in it (the merged tree may hold either), the voxels do not.
        ma_, mb_ = dict(a.metadata), dict(b.metadata)
        for m in (ma_, mb_):
            m.pop("file_mem_bytes", None)
        if ma_ != mb_:
            fail("%s: grid metadata differ:\n  %s\n  %s" % (what, sorted(ma_.items()), sorted(mb_.items())))
        if a.activeVoxelCount() != b.activeVoxelCount():
            fail("%s: %d vs %d active voxels" % (what, a.activeVoxelCount(), b.activeVoxelCount()))
        if a.activeVoxelCount() == 0:
            fail(what + ": no active voxels (nothing compared)")
        contained(a, b, what)
        contained(b, a, what)
    print("same: %s %s (%d grids)" % (fa, fb, len(ga)))


main()

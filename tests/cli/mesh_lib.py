# Independent readers for the tests of hfx mesh and hfx paint (no mesh library): a binary
# little-endian PLY parsed from its header with numpy, and an OBJ's v/f lines.
# Used as `python3 mesh_lib.py COMMAND ...` by tests/cli/cli_mesh.sh and cli_paint.sh.
import sys

import numpy as np

PLY_TYPES = {'char': 'i1', 'uchar': 'u1', 'short': 'i2', 'ushort': 'u2', 'int': 'i4', 'uint': 'u4',
             'float': 'f4', 'double': 'f8', 'int8': 'i1', 'uint8': 'u1', 'int32': 'i4', 'float32': 'f4'}


def read_ply(path):
    """Returns (vertex record array, list of faces, header text) of a binary little-endian PLY."""
    data = open(path, 'rb').read()
    end = data.index(b'end_header\n') + len(b'end_header\n')
    header = data[:end].decode('ascii')
    lines = header.splitlines()
    if lines[0] != 'ply' or lines[1] != 'format binary_little_endian 1.0':
        raise SystemExit(f'{path}: not a binary little-endian PLY: {lines[:2]}')
    elements, current = [], None
    for line in lines[2:]:
        words = line.split()
        if words[0] == 'element':
            current = [words[1], int(words[2]), []]
            elements.append(current)
        elif words[0] == 'property':
            current[2].append(words[1:])
    pos, vertices, faces = end, None, []
    for name, count, props in elements:
        if all(p[0] != 'list' for p in props):
            dtype = np.dtype([(p[1], '<' + PLY_TYPES[p[0]]) for p in props])
            rec = np.frombuffer(data, dtype=dtype, count=count, offset=pos)
            pos += dtype.itemsize * count
            if name == 'vertex':
                vertices = rec
        else:
            if name != 'face' or len(props) != 1:
                raise SystemExit(f'{path}: unexpected list element {name}')
            _, count_type, index_type, _ = props[0]
            ct, it = np.dtype('<' + PLY_TYPES[count_type]), np.dtype('<' + PLY_TYPES[index_type])
            for _ in range(count):
                n = int(np.frombuffer(data, ct, 1, pos)[0])
                pos += ct.itemsize
                faces.append([int(i) for i in np.frombuffer(data, it, n, pos)])
                pos += it.itemsize * n
    if pos != len(data):
        raise SystemExit(f'{path}: {len(data) - pos} bytes after the last element')
    return vertices, faces, header


def read_obj(path):
    points, colours, faces = [], [], []
    for line in open(path):
        w = line.split()
        if not w or w[0].startswith('#'):
            continue
        if w[0] == 'v':
            points.append([float(x) for x in w[1:4]])
            colours.append([float(x) for x in w[4:7]])
        elif w[0] == 'f':
            faces.append([int(x.split('/')[0]) - 1 for x in w[1:]])
    return np.array(points), np.array(colours), faces


def load(path):
    """points (n x 3), colours (n x 3 or 4, 0..1 floats; bytes divided by 255), faces, kind."""
    if path.endswith('.obj'):
        p, c, f = read_obj(path)
        return p, c, f, 'obj'
    v, f, header = read_ply(path)
    p = np.stack([v['x'], v['y'], v['z']], axis=1).astype(np.float64)
    names = [n for n in ('red', 'green', 'blue', 'alpha') if n in v.dtype.names]
    c = np.stack([v[n] for n in names], axis=1).astype(np.float64) if names else np.zeros((len(p), 0))
    kind = 'none'
    if names:
        kind = 'uchar' if v.dtype['red'] == np.uint8 else 'float'
        if kind == 'uchar':
            c = c / 255.0
    return p, c, f, kind


def srgb_to_linear(c):
    c = np.asarray(c, dtype=np.float64)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def topology(faces, nverts):
    """(closed, euler, nonmanifold_edges): closed when every edge has exactly two faces, and
    each edge is used once in each direction (consistent orientation)."""
    edges = {}
    for f in faces:
        for i in range(len(f)):
            a, b = f[i], f[(i + 1) % len(f)]
            edges.setdefault((min(a, b), max(a, b)), []).append((a, b))
    bad = sum(1 for uses in edges.values() if len(uses) != 2 or uses[0] == uses[1])
    used = len({v for f in faces for v in f})
    return bad == 0, used - len(edges) + len(faces), bad


def signed_volume(points, faces):
    vol = 0.0
    for f in faces:
        a = points[f[0]]
        for i in range(1, len(f) - 1):
            vol += np.dot(a, np.cross(points[f[i]], points[f[i + 1]])) / 6.0
    return vol


if __name__ == '__main__':
    cmd, path = sys.argv[1], sys.argv[2]
    p, c, f, kind = load(path)
    if cmd == 'points':        # the vertices, one a line (for hfx eval --points)
        for q in p:
            print(f'{q[0]!r} {q[1]!r} {q[2]!r}')
    elif cmd == 'colours':     # the colours as 0..1 numbers, one vertex a line
        for q in c:
            print(' '.join(repr(float(x)) for x in q))
    elif cmd == 'summary':     # vertices faces colour-kind channels closed euler signed-volume
        closed, euler, _ = topology(f, len(p))
        print(len(p), len(f), kind, c.shape[1], int(closed), euler, f'{signed_volume(p, f):.6f}')
    else:
        raise SystemExit('unknown command ' + cmd)

"""bake_vdb, mesh and paint from Python against the hfx command's own files."""
import os
import subprocess

import numpy as np
import pytest

import hfx

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXAMPLES = os.path.join(ROOT, 'examples')
HFX_CLI = os.environ.get('HFX_CLI', os.path.join(ROOT, 'build', 'hfx'))
FIG8 = os.path.join(EXAMPLES, 'paper_fig8_textured_union.hf')
BLOCK = os.path.join(EXAMPLES, 'drilled_block.hf')


def cli(*args):
    return subprocess.run([HFX_CLI] + [str(a) for a in args], capture_output=True, text=True, check=True)


def grids(path):
    vdb = pytest.importorskip('pyopenvdb')
    out = {}
    for g in vdb.readAllGridMetadata(str(path)):
        grid = vdb.read(str(path), g.name)
        out[g.name] = (grid.activeVoxelCount(), grid.evalActiveVoxelBoundingBox(), grid.transform.voxelSize())
    return out


def test_bake_vdb_equals_the_command(tmp_path):
    ev = hfx.load(FIG8).compile()
    r = hfx.bake_vdb(ev, tmp_path / 'a.vdb', res=48)
    assert r.files == 1 and r.surface_voxels > 1000 and r.voxel_size > 0
    cli('vdb', FIG8, '-o', tmp_path / 'b.vdb', '--res', 48)
    a, b = grids(tmp_path / 'a.vdb'), grids(tmp_path / 'b.vdb')
    assert set(a) == set(b) >= {'surface', 'density', 'color'}
    assert a == b


def test_bake_vdb_sequence_names_and_cancel(tmp_path):
    ev = hfx.load(os.path.join(EXAMPLES, 'sphere_to_torus.hf')).compile()
    r = hfx.bake_vdb(ev, tmp_path / 'seq.vdb', res=24, frames=(1, 3), times=(0, 1))
    assert r.files == 3
    assert sorted(os.listdir(tmp_path)) == ['seq.0001.vdb', 'seq.0002.vdb', 'seq.0003.vdb']
    old = (tmp_path / 'seq.0001.vdb').read_bytes()
    with pytest.raises(hfx.Cancelled):
        hfx.bake_vdb(ev, tmp_path / 'seq.vdb', res=24, frames=(1, 3), progress=lambda f, s: s == 'attributes' or f > 0.2)
    assert (tmp_path / 'seq.0001.vdb').read_bytes() == old or len(os.listdir(tmp_path)) == 3
    assert not [n for n in os.listdir(tmp_path) if 'tmp' in n]
    with pytest.raises(hfx.HfxError, match='maps'):
        hfx.bake_vdb(ev, tmp_path / 'x.vdb', maps={'heat': (7,)})


def test_bake_vdb_resume_and_limits(tmp_path):
    ev = hfx.load(os.path.join(EXAMPLES, 'sphere_to_torus.hf')).compile()
    hfx.bake_vdb(ev, tmp_path / 'seq.vdb', res=24, frames=(1, 3))
    first = (tmp_path / 'seq.0001.vdb').read_bytes()
    os.remove(tmp_path / 'seq.0002.vdb')
    r = hfx.bake_vdb(ev, tmp_path / 'seq.vdb', res=24, frames=(1, 3), resume=True)
    assert (r.files, r.kept) == (1, 2)
    assert (tmp_path / 'seq.0001.vdb').read_bytes() == first
    with pytest.raises(hfx.HfxError, match='more than the limit'):
        hfx.bake_vdb(ev, tmp_path / 'big.vdb', res=400, max_memory=1e6)
    with pytest.raises(hfx.HfxError, match='is a folder'):
        hfx.bake_vdb(ev, tmp_path, res=24)
    assert not (tmp_path / 'big.vdb').exists()


def test_mesh_file_equals_the_command_and_arrays_match(tmp_path):
    ev = hfx.load(FIG8).compile()
    m = hfx.mesh(ev, tmp_path / 'a.ply', res=40)
    cli('mesh', FIG8, '-o', tmp_path / 'b.ply', '--res', 40)
    assert (tmp_path / 'a.ply').read_bytes() == (tmp_path / 'b.ply').read_bytes()
    assert m.points.shape[1] == 3 and len(m.triangles) >= len(m.face_starts) - 1
    assert m.triangles.max() < len(m.points) and m.colors.shape == (len(m.points), 3)
    # Most vertices lie on F = 0 (projected; projection moves a vertex at most a voxel).
    f, s = ev.eval(m.points.astype(np.float64))
    assert np.median(np.abs(f)) < 1e-5
    bare = hfx.mesh(ev, res=40, color=False)
    assert bare.colors is None and np.array_equal(bare.points, m.points)


def test_paint_points_and_files(tmp_path):
    model = hfx.parse('-- colorspace: sRGB\nmy_model(x[3], a[1], s[3]) { s[1] = 0.25 + 0.5 * x[1]; '
                      's[2] = 0.5; s[3] = 1 / x[3]; my_model = 1 - x[1]*x[1]; }')
    ev = model.compile()
    pts = np.array([[0.0, 0, 1], [0.5, 0, 2], [0.2, 0, 0]])
    rgb, errors = hfx.paint(ev, pts, errors=True)
    assert rgb.shape == (3, 3) and errors == 1
    assert np.allclose(rgb[0], [0.25, 0.5, 1.0], atol=1e-6) and np.allclose(rgb[1], [0.5, 0.5, 0.5], atol=1e-6)
    assert np.allclose(rgb[2], [1, 0, 1])  # a runtime error: magenta
    lin = hfx.paint(ev, pts[:2], to='lin_rec709')
    assert lin[0, 0] == pytest.approx(((0.25 + 0.055) / 1.055) ** 2.4, rel=1e-5)
    block = hfx.load(BLOCK).compile()
    hfx.mesh(block, tmp_path / 'block.ply', res=24, color=False)
    n = hfx.paint_file(hfx.load(FIG8).compile(), tmp_path / 'block.ply', tmp_path / 'painted.ply')
    cli('paint', tmp_path / 'block.ply', FIG8, '-o', tmp_path / 'painted_cli.ply')
    assert n == 0 and (tmp_path / 'painted.ply').read_bytes() == (tmp_path / 'painted_cli.ply').read_bytes()


def test_tiles_merge_to_the_one_piece_bake(tmp_path):
    ev = hfx.load(FIG8).compile()
    hfx.bake_vdb(ev, tmp_path / 'whole.vdb', res=48)
    for i in (1, 2, 3):
        hfx.bake_vdb(ev, tmp_path / 'part.vdb', res=48, tile=(i, 3))
    parts = sorted(str(p) for p in tmp_path.glob('part.tile*of3.vdb'))
    assert len(parts) == 3
    hfx.merge_vdb_tiles(parts, tmp_path / 'merged.vdb')
    assert grids(tmp_path / 'merged.vdb') == grids(tmp_path / 'whole.vdb')
    with pytest.raises(hfx.HfxError, match='tile'):
        hfx.merge_vdb_tiles(parts[:2], tmp_path / 'bad.vdb')
    assert not (tmp_path / 'bad.vdb').exists()


def test_timeout_stops_a_call():
    # 20,000 loop trips at each of 512 x 512 pixels: seconds of work, stopped after 0.2 s.
    ev = hfx.parse('my_model(x[3], a[1]) { i = 0; while i < 20000 + x[1]*0 loop i = i + 1; endloop; '
                   'my_model = 1 - x[1]*x[1] + 0*i; }').compile()
    with pytest.raises(hfx.HfxError, match='time limit of 0.2 s'):
        ev.slice(512, 512, timeout=0.2)
    with pytest.raises(hfx.HfxError, match='timeout'):
        ev.slice(4, 4, timeout=float('nan'))
    assert ev.slice(4, 4, timeout=60).f.shape == (4, 4)


def test_mesh_memory_limit_names_the_python_argument(tmp_path):
    ev = hfx.load(FIG8).compile()
    with pytest.raises(hfx.HfxError, match='(?s)more than the limit.*max_memory'):
        hfx.mesh(ev, tmp_path / 'big.ply', res=400, max_memory=1e6)
    assert not (tmp_path / 'big.ply').exists()
    m = hfx.mesh(ev, res=24, max_memory=1e9, space_check=False)
    assert len(m.points) > 100


def test_compile_limits_are_arguments():
    model = hfx.parse('my_model(x[3], a[1]) { array v[1]; v[1] = 0; i = 0;'
                      ' while (i < 50) loop v[1] = v[1] + x[1] * i; i = i + 1; endloop;'
                      ' my_model = 1 - v[1]^2; }')
    assert model.compile().tape_size > 0
    with pytest.raises(hfx.ModelError, match='(?s)iteration limit.*loop_limit'):
        model.compile(loop_limit=10)
    with pytest.raises(hfx.ModelError, match='(?s)tape-size limit.*tape_limit'):
        model.compile(tape_limit=3)
    with pytest.raises(hfx.ModelError, match='(?s)compile budget.*compile_limit'):
        model.compile(compile_limit=5)
    with pytest.raises(hfx.HfxError, match='loop_limit must be a whole number'):
        model.compile(loop_limit=0)

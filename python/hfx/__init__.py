"""hfx: HyperFun models (constructive hypervolumes) from Python, over libhfx's C API.

Pure Python (ctypes) and numpy: it runs with Debian's /usr/bin/python3 and inside Blender.

    import hfx, numpy as np
    m = hfx.load("examples/drilled_block.hf")          # raises hfx.ModelError with every diagnostic
    print([o.name for o in m.objects])
    ev = m.compile("my_model", a=[])                    # an object for fixed a[]
    f, s = ev.eval(np.array([[0, 0, 0], [0, 0, 1.5]]))  # F (> 0 inside) and s[] per point
    img = ev.slice(256, 256, region=(-1.6, 1.6, -1.6, 1.6)).f
    hfx.pov_include(ev, "out/block.inc")                # what `hfx pov` writes
    hfx.bake_vdb(ev, "out/block.vdb", res=128)          # what `hfx vdb` writes
    m = hfx.mesh(ev, res=96)                            # arrays (m.points, m.triangles, m.colors)
    rgb = hfx.paint(ev, points)                         # the model's colour at points

Long operations take `progress` (a callable progress(fraction, stage); a true return
cancels) and `cancel` (an hfx.CancelToken another thread may set); a cancelled operation
raises hfx.Cancelled and writes nothing. Every failure is an hfx.HfxError whose message says
what is wrong and how to fix it (file:line:col where the model is at fault).
"""
import ctypes as C
import os
import threading
from dataclasses import dataclass
from typing import Optional, Sequence

import numpy as np

from . import _capi

_lib, library_path = _capi.load_library()

__version__ = _lib.hfx_version_string().decode()
api_version = _lib.hfx_api_version()

__all__ = ['load', 'parse', 'Model', 'ObjectInfo', 'Diagnostic', 'Evaluator', 'Bounds', 'Slice', 'PovResult',
           'CancelToken', 'HfxError', 'ModelError', 'RuntimeEvalError', 'Cancelled', 'pov_include',
           'bake_vdb', 'VdbResult', 'merge_vdb_tiles', 'mesh', 'Mesh', 'paint', 'paint_file',
           'farm', 'library_path', 'api_version']


# ---- errors ---------------------------------------------------------------------------------
class HfxError(Exception):
    """A failure of hfx: the message says what and how to fix it."""


class ModelError(HfxError):
    """A model with errors; `diagnostics` holds every one (file, line, column, message)."""

    def __init__(self, message, diagnostics=()):
        super().__init__(message)
        self.diagnostics = list(diagnostics)


class RuntimeEvalError(HfxError):
    """A runtime error of the model at a point (division by zero, ...), with its place in the model."""


class Cancelled(HfxError):
    """The operation was cancelled (its token was set or its progress callback returned true)."""


@dataclass
class Diagnostic:
    severity: str  # 'error', 'warning', 'note'
    line: int      # 1-based, 0 = unknown
    col: int
    message: str
    text: str      # "file:line:col: error: message", the source line and a caret

    def __str__(self):
        return self.text.rstrip('\n')


@dataclass
class ObjectInfo:
    name: str
    x_dim: int
    a_dim: int
    s_dim: int  # 0: no s[]


class CancelToken:
    """A cancel flag for long operations; cancel() is safe from any thread."""

    def __init__(self):
        self._h = _lib.hfx_cancel_new()
        if not self._h:
            raise MemoryError('hfx_cancel_new')

    def cancel(self):
        _lib.hfx_cancel_set(self._h)

    def reset(self):
        _lib.hfx_cancel_reset(self._h)

    @property
    def cancelled(self):
        return bool(_lib.hfx_cancel_is_set(self._h))

    def __del__(self):
        if getattr(self, '_h', None):
            _lib.hfx_cancel_free(self._h)
            self._h = None


# ---- models -----------------------------------------------------------------------------------
_SEVERITY = {0: 'error', 1: 'warning', 2: 'note'}


class Model:
    """A parsed and checked HyperFun program (immutable; share it freely)."""

    def __init__(self, handle, name):
        self._h = handle
        self.name = name
        n = _lib.hfx_program_diag_count(handle)
        self.diagnostics = [Diagnostic(_SEVERITY.get(_lib.hfx_program_diag_severity(handle, i), 'error'),
                                       _lib.hfx_program_diag_line(handle, i), _lib.hfx_program_diag_col(handle, i),
                                       _lib.hfx_program_diag_message(handle, i).decode(errors='replace'),
                                       _lib.hfx_program_diag_text(handle, i).decode(errors='replace'))
                            for i in range(n)]
        if not _lib.hfx_program_ok(handle):
            errors = [d for d in self.diagnostics if d.severity == 'error']
            text = _lib.hfx_program_diagnostics(handle).decode(errors='replace').rstrip('\n')
            _lib.hfx_program_free(handle)
            self._h = None
            raise ModelError(text or f'{name}: the model has errors', errors)
        self.objects = [ObjectInfo(_lib.hfx_program_object_name(handle, i).decode(),
                                   _lib.hfx_program_object_x_dim(handle, i), _lib.hfx_program_object_a_dim(handle, i),
                                   _lib.hfx_program_object_s_dim(handle, i))
                        for i in range(_lib.hfx_program_object_count(handle))]

    @property
    def warnings(self):
        return [d for d in self.diagnostics if d.severity == 'warning']

    @property
    def default_object(self) -> ObjectInfo:
        """my_model if present, else the first object (as the original interpreter chooses)."""
        return self.objects[_lib.hfx_program_default_object(self._h)]

    def object(self, name=None) -> ObjectInfo:
        return self.objects[self._index(name)]

    def _index(self, name):
        if name is None:
            return _lib.hfx_program_default_object(self._h)
        i = _lib.hfx_program_find_object(self._h, name.encode())
        if i < 0:
            raise HfxError(f"{self.name}: no object '{name}'; the objects are "
                           + ', '.join(o.name for o in self.objects))
        return i

    def compile(self, object: Optional[str] = None, a: Sequence[float] = (), s: Sequence[float] = (),
                colorspace: Optional[str] = None, ocio_config: Optional[str] = None,
                loop_limit: Optional[int] = None, compile_limit: Optional[int] = None,
                tape_limit: Optional[int] = None):
        """The object (default: my_model, else the first) compiled for a[] (missing values: 0),
        with s[] starting at `s` at every point (missing: 0). Its Lab / OkLab functions read the
        model's colours as authored in `colorspace` (default: the model's `-- colorspace:` line,
        else sRGB) of the OCIO config `ocio_config` (default: $OCIO, else hfx.ocio). The limits
        (docs/robustness.md; None: the defaults): loop_limit, the while-loop trips at a point
        (10,000,000); compile_limit, the compile budget in steps (5,000,000); tape_limit, the
        tape's instructions (1,000,000)."""
        i = self._index(object)
        av = (C.c_double * max(1, len(a)))(*[float(v) for v in a])
        sv = (C.c_double * max(1, len(s)))(*[float(v) for v in s])
        limits = _capi.CompileLimits()
        _lib.hfx_compile_limits_init(C.byref(limits))
        for name, field, value in (('loop_limit', 'loop_limit', loop_limit),
                                   ('compile_limit', 'max_compile_work', compile_limit),
                                   ('tape_limit', 'max_tape_size', tape_limit)):
            if value is not None:
                if isinstance(value, bool) or not isinstance(value, int) or value < 1 or value >= 2 ** 64:
                    raise HfxError(f'compile: {name} must be a whole number >= 1 (got {value!r})')
                setattr(limits, field, value)
        err = C.create_string_buffer(4096)
        h = _lib.hfx_evaluator_new_in(self._h, i, av, len(a), sv, len(s), _opt_text(ocio_config),
                                      _opt_text(colorspace), C.byref(limits), err, len(err))
        if not h:
            raise ModelError(err.value.decode(errors='replace'))
        return Evaluator(h, self)

    def __del__(self):
        if getattr(self, '_h', None):
            _lib.hfx_program_free(self._h)
            self._h = None


def parse(text: str, name: str = '<text>') -> Model:
    """Parses HyperFun text; raises ModelError listing every error."""
    data = text.encode() if isinstance(text, str) else bytes(text)
    return Model(_lib.hfx_parse_text(name.encode(), data, len(data)), name)


def load(path) -> Model:
    """Reads and parses a .hf file (or a .vm tape); raises ModelError listing every error."""
    path = os.fspath(path)
    return Model(_lib.hfx_parse_file(path.encode()), path)


# ---- runs: progress, cancel, errors -------------------------------------------------------------
class _Run:
    """An hfx_run for one call: the progress callable, the token, the error buffer."""

    def __init__(self, progress=None, cancel: Optional[CancelToken] = None, threads: int = 0, timeout: float = 0.0):
        self.run = _capi.Run()
        _lib.hfx_run_init(C.byref(self.run))
        self.run.timeout = float(timeout)  # seconds (0: no limit); past it the call raises
        self.buf = C.create_string_buffer(4096)
        self.run.error = C.cast(self.buf, C.c_char_p)
        self.run.error_size = len(self.buf)
        self.run.threads = int(threads)
        self.cancel = cancel
        if cancel is not None:
            self.run.cancel = cancel._h
        self.exc = None
        self.lock = threading.Lock()
        if progress is not None:
            def report(_user, fraction, stage):
                try:
                    return 1 if progress(float(fraction), stage.decode() if stage else '') else 0
                except BaseException as e:  # an exception in the callback cancels and is re-raised
                    with self.lock:
                        self.exc = self.exc or e
                    return 1
            self.callback = _capi.PROGRESS_FN(report)  # kept alive for the call
            self.run.progress = self.callback

    def check(self, status, what):
        if self.exc is not None:
            raise self.exc
        msg = self.buf.value.decode(errors='replace')
        if status == _capi.OK:
            return msg
        if status == _capi.CANCELLED:
            raise Cancelled(f'{what}: {msg}')
        raise HfxError(f'{what}: {msg}' if status == _capi.FAILED else f'{what}: invalid arguments: {msg}')


def _doubles(values):
    values = [float(v) for v in (values or [])]
    return (C.c_double * max(1, len(values)))(*values), len(values)


# ---- evaluators ---------------------------------------------------------------------------------
@dataclass
class Bounds:
    status: str            # 'found', 'empty', 'unbounded'
    lo: np.ndarray
    hi: np.ndarray


@dataclass
class Slice:
    f: np.ndarray                  # (height, width) float32, row 0 at the top (largest v)
    s: Optional[np.ndarray]        # (height, width, s_dim) with attributes=True, else None
    errors: np.ndarray             # (height, width) bool: a runtime error stopped the pixel
    error_count: int = 0
    first_error: str = ''          # its message and place in the model


class Evaluator:
    """A compiled object: evaluate points, slice, bound, and hand it to host operations.
    Thread-safe: several threads may evaluate at once."""

    def __init__(self, handle, model):
        self._h = handle
        self.model = model
        self.name = _lib.hfx_evaluator_object_name(handle).decode()
        self.x_dim = _lib.hfx_evaluator_x_dim(handle)
        self.a_dim = _lib.hfx_evaluator_a_dim(handle)
        self.s_dim = _lib.hfx_evaluator_s_dim(handle)
        self.tape_size = _lib.hfx_evaluator_tape_size(handle)

    def eval(self, points, errors: bool = False):
        """F and s[] at points: an array (n, x_dim) (or one point (x_dim,)). Returns (f, s) with
        f (n,) and s (n, s_dim) float64 — or (f, s, err) with errors=True, err (n,) bool. A point
        with a runtime error has f = 0 and s = 0; ev.at(x) raises its message instead."""
        p = np.ascontiguousarray(points, dtype=np.float64)
        single = p.ndim == 1
        if single:
            p = p.reshape(1, -1)
        if p.ndim != 2 or p.shape[1] != self.x_dim:
            raise HfxError(f"eval: points must have {self.x_dim} coordinates each (object '{self.name}' has "
                           f"x[{self.x_dim}]); got an array of shape {np.shape(points)}")
        n = p.shape[0]
        f = np.zeros(n, dtype=np.float64)
        s = np.zeros((n, self.s_dim), dtype=np.float64)
        err = np.zeros(n, dtype=np.uint8)
        dp = C.POINTER(C.c_double)
        r = _lib.hfx_eval_batch(self._h, n, p.ctypes.data_as(dp), f.ctypes.data_as(dp),
                                s.ctypes.data_as(dp) if self.s_dim else None, err.ctypes.data_as(C.POINTER(C.c_uint8)))
        if r < 0:
            raise HfxError('eval: invalid arguments')
        if single:
            f, s, err = f[:1], s[:1], err[:1]
        return (f, s, err.astype(bool)) if errors else (f, s)

    def at(self, x):
        """F and s[] at one point (a sequence of x_dim numbers); raises RuntimeEvalError."""
        xv = np.ascontiguousarray(x, dtype=np.float64).reshape(-1)
        if xv.size != self.x_dim:
            raise HfxError(f"at: give {self.x_dim} coordinates (object '{self.name}' has x[{self.x_dim}])")
        f = C.c_double()
        s = np.zeros(max(1, self.s_dim), dtype=np.float64)
        err = C.create_string_buffer(1024)
        dp = C.POINTER(C.c_double)
        r = _lib.hfx_eval(self._h, xv.ctypes.data_as(dp), C.byref(f), s.ctypes.data_as(dp), err, len(err))
        if r == 0:
            raise RuntimeEvalError(err.value.decode(errors='replace'))
        if r < 0:
            raise HfxError('at: invalid arguments')
        return f.value, s[:self.s_dim].copy()

    def bounds(self, at=None, progress=None, cancel=None, threads=0, timeout=0.0) -> Bounds:
        """The box around every point where F >= 0, found by interval culling in [-1000, 1000]^3;
        `at` gives the other coordinates (x[4..] of a 4-D model)."""
        run = _Run(progress, cancel, threads, timeout)
        o = _capi.BoundsOptions()
        _lib.hfx_bounds_options_init(C.byref(o))
        av, n = _doubles(at)
        o.at, o.at_count = av, n
        lo, hi, found = (C.c_double * 3)(), (C.c_double * 3)(), C.c_int()
        run.check(_lib.hfx_bounds(self._h, C.byref(o), lo, hi, C.byref(found), C.byref(run.run)), 'bounds')
        status = {_capi.BOUNDS_FOUND: 'found', _capi.BOUNDS_EMPTY: 'empty'}.get(found.value, 'unbounded')
        return Bounds(status, np.array(lo[:]), np.array(hi[:]))

    def slice(self, width=256, height=256, region=(-1.0, 1.0, -1.0, 1.0), axes=(0, 1), at=None,
              attributes=False, progress=None, cancel=None, threads=0, timeout=0.0) -> Slice:
        """F on a width x height grid of pixel centres over region (u0, u1, v0, v1) of the
        coordinates `axes` (0-based), the others at `at`; s[] too with attributes=True."""
        run = _Run(progress, cancel, threads, timeout)
        o = _capi.SliceOptions()
        _lib.hfx_slice_options_init(C.byref(o))
        o.width, o.height = int(width), int(height)
        o.u0, o.u1, o.v0, o.v1 = (float(v) for v in region)
        o.axis_u, o.axis_v = int(axes[0]), int(axes[1])
        av, n = _doubles(at)
        o.at, o.at_count = av, n
        o.attributes = 1 if attributes else 0
        f = np.zeros((o.height, o.width), dtype=np.float32)
        s = np.zeros((o.height, o.width, self.s_dim), dtype=np.float32) if attributes and self.s_dim else None
        err = np.zeros((o.height, o.width), dtype=np.uint8)
        count = C.c_long()
        fp = C.POINTER(C.c_float)
        msg = run.check(_lib.hfx_slice(self._h, C.byref(o), f.ctypes.data_as(fp),
                                       s.ctypes.data_as(fp) if s is not None else None,
                                       err.ctypes.data_as(C.POINTER(C.c_uint8)), C.byref(count), C.byref(run.run)),
                        'slice')
        return Slice(f, s, err.astype(bool), count.value, msg)

    def __call__(self, x):
        return self.at(x)

    def __del__(self):
        if getattr(self, '_h', None):
            _lib.hfx_evaluator_free(self._h)
            self._h = None


# ---- host operations ------------------------------------------------------------------------------
@dataclass
class PovResult:
    mode: str              # 'sdl' or 'df3'
    files: int
    max_gradient: float
    band: float
    box: np.ndarray        # x0, y0, z0, x1, y1, z1
    errors: int
    note: str


def pov_include(evaluator: Evaluator, path, mode='auto', prefix=None, box=None, color=None, opacity=None,
                colorspace=None, ocio_config=None, at=None, df3_res=128, gradient_res=128,
                progress=None, cancel=None, threads=0, timeout=0.0) -> PovResult:
    """Writes a POV-Ray 3.7 include for the evaluator's object, as `hfx pov` does (see
    docs/povray.md): mode 'auto' | 'sdl' | 'df3'; box (x0, y0, z0, x1, y1, z1) or found;
    color: three 0-based s[] indices (default: s1..s3 when there are three or more; False:
    none); opacity: one index; `at` gives x[1..] values, fixing x[4..] at them."""
    modes = {'auto': _capi.POV_AUTO, 'sdl': _capi.POV_SDL, 'df3': _capi.POV_DF3}
    if mode not in modes:
        raise HfxError(f"pov_include: mode '{mode}' is not one of auto, sdl, df3")
    run = _Run(progress, cancel, threads, timeout)
    o = _capi.PovOptions()
    _lib.hfx_pov_options_init(C.byref(o))
    o.mode = modes[mode]
    keep = []  # byte strings alive for the call
    if prefix:
        keep.append(prefix.encode())
        o.prefix = keep[-1]
    if box is not None:
        o.has_box = 1
        o.box[:] = [float(v) for v in box]
    if color is False:
        o.color[:] = [-2, -2, -2]
    elif color is not None:
        o.color[:] = [int(c) for c in color]
    if opacity is not None:
        o.opacity = int(opacity)
    if colorspace:
        keep.append(colorspace.encode())
        o.colorspace = keep[-1]
    if ocio_config:
        keep.append(os.fspath(ocio_config).encode())
        o.ocio_config = keep[-1]
    av, n = _doubles(at)
    o.at, o.at_count = av, n
    o.df3_res, o.gradient_res = int(df3_res), int(gradient_res)
    res = _capi.PovResult()
    res.size = C.sizeof(res)
    run.check(_lib.hfx_pov_include(evaluator._h, os.fspath(path).encode(), C.byref(o), C.byref(res),
                                   C.byref(run.run)), 'pov_include')
    return PovResult('sdl' if res.mode == _capi.POV_SDL else 'df3', res.files, res.max_gradient, res.band,
                     np.array(res.box[:]), res.errors, res.note.decode(errors='replace'))


def _opt_text(value):
    """None stays NULL; a str or path becomes bytes (ctypes keeps them for the call)."""
    return None if value is None else os.fspath(value).encode()


def _strings(keep, value):
    if value is None:
        return None
    keep.append(os.fspath(value).encode() if not isinstance(value, bytes) else value)
    return keep[-1]


def _color_indices(color, s_dim):
    """None: the default (s1..s3 with three attributes or more); False: none; else 3 indices."""
    if color is None:
        return [-1, -1, -1]
    if color is False:
        return [-2, -2, -2]
    c = [int(v) for v in color]
    if len(c) != 3:
        raise HfxError(f'color: give three 0-based attribute indices (e.g. (0, 1, 2)), not {color!r}')
    return c


def _grid_options(o, res, voxel_size, box):
    """The grid fields bakes and meshes share: res, or voxel_size; a given box, else found."""
    o.res = int(res)
    if voxel_size is not None:
        o.voxel_size = float(voxel_size)
    if box is not None:
        o.has_box = 1
        o.box[:] = [float(v) for v in box]


def _vdb_options(res, voxel_size, box, band, grids, maps, color_name, colorspace, to, ocio_config, half, at, frames,
                 times):
    """The hfx_vdb_options of bake_vdb's arguments (and the bytes they point to, to keep alive)."""
    o = _capi.VdbOptions()
    _lib.hfx_vdb_options_init(C.byref(o))
    keep = []
    _grid_options(o, res, voxel_size, box)
    o.band = int(band)
    if grids is not None:
        o.grids = _strings(keep, ','.join(grids))
    if maps is not None:
        o.maps = _strings(keep, ';'.join(f"{name}={','.join(f's{int(i) + 1}' for i in idx)}"
                                         for name, idx in maps.items()))
    o.color_name = _strings(keep, color_name)
    o.colorspace = _strings(keep, colorspace)
    o.target_colorspace = _strings(keep, to)
    o.ocio_config = _strings(keep, ocio_config)
    o.half = 1 if half else 0
    av, n = _doubles(at)
    o.at, o.at_count = av, n
    if frames is not None:
        o.has_frames = 1
        o.frame_first, o.frame_last = int(frames[0]), int(frames[1])
        o.t0, o.t1 = float(times[0]), float(times[1])
    return o, keep


@dataclass
class VdbResult:
    files: int
    box: np.ndarray
    voxel_size: float
    points: tuple
    surface_voxels: int
    errors: int
    kept: int = 0                # resume=True: files kept as they were


def bake_vdb(evaluator: Evaluator, path, res=128, voxel_size=None, box=None, band=3, grids=None, maps=None,
             color_name=None, colorspace=None, to=None, ocio_config=None, half=False, at=None, frames=None,
             times=(0.0, 1.0), tile=None, resume=False, space_check=True, max_memory=None,
             progress=None, cancel=None, threads=0, timeout=0.0) -> VdbResult:
    """Bakes the object into an OpenVDB file, as `hfx vdb` does (docs/vdb.md): a level set
    `surface`, a fog `density` and a grid per map. maps: {"color": (0, 1, 2), "heat": (3,)}
    (0-based s[]; default: colour from s1..s3 when there are three or more; {} none); `to`:
    the space the colour is written in (default lin_rec709; "Linear" in Blender's config);
    frames=(first, last) bakes a sequence with x[4] running over `times`, path's '#' run (or
    .#### before the extension) naming each frame; tile=(i, n) bakes region tile i of n only
    (a partial file, path.tileIofN.vdb, that merge_vdb_tiles joins exactly). resume=True keeps
    the files that exist and carry this bake's id (VdbResult.kept counts them); space_check=False
    writes even when a file's estimate exceeds the free space; max_memory: the bytes the bake's
    estimated memory may take (default 80% of the machine's); timeout: seconds (0: none);
    docs/robustness.md."""
    run = _Run(progress, cancel, threads, timeout)
    o, keep = _vdb_options(res, voxel_size, box, band, grids, maps, color_name, colorspace, to, ocio_config, half,
                           at, frames, times)
    if tile is not None:
        o.tile_index, o.tile_count = int(tile[0]), int(tile[1])
    o.resume = 1 if resume else 0
    o.no_space_check = 0 if space_check else 1
    o.max_memory = float(max_memory) if max_memory is not None else 0.0
    res_ = _capi.VdbResult()
    res_.size = C.sizeof(res_)
    run.check(_lib.hfx_bake_vdb(evaluator._h, os.fspath(path).encode(), C.byref(o), C.byref(res_), C.byref(run.run)),
              'bake_vdb')
    return VdbResult(res_.files, np.array(res_.box[:]), res_.voxel_size, tuple(res_.points[:]), res_.surface_voxels,
                     res_.errors, res_.kept)


def merge_vdb_tiles(parts, output, progress=None, cancel=None):
    """Joins every tile of one bake (bake_vdb(..., tile=(i, n))) into `output`, the one-piece
    bake voxel for voxel; parts of other bakes, duplicates or missing tiles raise HfxError."""
    run = _Run(progress, cancel)
    names = [os.fspath(p).encode() for p in parts]
    arr = (C.c_char_p * max(1, len(names)))(*names)
    run.check(_lib.hfx_merge_vdb_tiles(arr, len(names), os.fspath(output).encode(), C.byref(run.run)),
              'merge_vdb_tiles')


@dataclass
class Mesh:
    points: np.ndarray           # (n, 3) float32
    face_starts: np.ndarray      # (faces + 1,) uint32: face f is face_vertices[face_starts[f]:face_starts[f + 1]]
    face_vertices: np.ndarray    # uint32
    triangles: np.ndarray        # (m, 3) uint32: the faces as triangle fans
    colors: Optional[np.ndarray]  # (n, 3 or 4) float32, or None


def _array(ptr, count, dtype):
    if not ptr or count == 0:
        return np.zeros(0, dtype=dtype)
    return np.ctypeslib.as_array(ptr, shape=(count,)).astype(dtype, copy=True)


def mesh(evaluator: Evaluator, path=None, res=128, voxel_size=None, box=None, adaptivity=0.0, project=True,
         color=None, opacity=None, colorspace=None, to=None, ocio_config=None, float_colors=False, at=None,
         progress=None, cancel=None, threads=0, timeout=0.0, space_check=True, max_memory=None) -> Mesh:
    """The object's surface as a mesh, as `hfx mesh` makes it (docs/mesh.md): written to `path`
    (.ply/.obj) when given, and returned as arrays. Colours from s[] (color: three 0-based
    indices, default s1..s3; False: none) converted to `to` (default sRGB; "Linear" in
    Blender's config). space_check=False writes even when the file's estimate exceeds the free
    space; max_memory: the bytes the mesh's estimated memory may take (default 80% of the
    machine's)."""
    run = _Run(progress, cancel, threads, timeout)
    o = _capi.MeshOptions()
    _lib.hfx_mesh_options_init(C.byref(o))
    keep = []
    _grid_options(o, res, voxel_size, box)
    o.adaptivity = float(adaptivity)
    o.project = 1 if project else 0
    o.color[:] = _color_indices(color, evaluator.s_dim)
    o.opacity = -1 if opacity is None else int(opacity)
    o.colorspace = _strings(keep, colorspace)
    o.target_colorspace = _strings(keep, to)
    o.ocio_config = _strings(keep, ocio_config)
    o.float_colors = 1 if float_colors else 0
    av, n = _doubles(at)
    o.at, o.at_count = av, n
    o.no_space_check = 0 if space_check else 1
    o.max_memory = float(max_memory) if max_memory is not None else 0.0
    h = C.c_void_p()
    run.check(_lib.hfx_make_mesh(evaluator._h, os.fspath(path).encode() if path else None, C.byref(o), C.byref(h),
                                 C.byref(run.run)), 'mesh')
    try:
        npts = _lib.hfx_mesh_point_count(h)
        nf = _lib.hfx_mesh_face_count(h)
        starts = _array(_lib.hfx_mesh_face_starts(h), nf + 1, np.uint32)
        verts = _array(_lib.hfx_mesh_face_vertices(h), int(starts[-1]) if nf else 0, np.uint32)
        ntri = _lib.hfx_mesh_triangle_count(h)
        ch = _lib.hfx_mesh_color_channels(h)
        return Mesh(_array(_lib.hfx_mesh_points(h), npts * 3, np.float32).reshape(-1, 3), starts, verts,
                    _array(_lib.hfx_mesh_triangles(h), ntri * 3, np.uint32).reshape(-1, 3),
                    _array(_lib.hfx_mesh_colors(h), npts * ch, np.float32).reshape(-1, ch) if ch else None)
    finally:
        _lib.hfx_mesh_free(h)


def _paint_options(evaluator, color, opacity, colorspace, to, ocio_config, at, transform, float_colors, keep):
    o = _capi.PaintOptions()
    _lib.hfx_paint_options_init(C.byref(o))
    o.color[:] = _color_indices(color, evaluator.s_dim)
    o.opacity = -1 if opacity is None else int(opacity)
    o.colorspace = _strings(keep, colorspace)
    o.target_colorspace = _strings(keep, to)
    o.ocio_config = _strings(keep, ocio_config)
    av, n = _doubles(at)
    keep.append(av)
    o.at, o.at_count = av, n
    if transform is not None:
        t = np.asarray(transform, dtype=np.float64)
        if t.shape == (4, 4):
            t = t[:3]
        if t.shape != (3, 4):
            raise HfxError('transform: give a 3x4 [M | t] or a 4x4 matrix')
        o.has_transform = 1
        o.transform[:] = list(t.ravel())
    o.float_colors = 1 if float_colors else 0
    return o


def paint(evaluator: Evaluator, points, color=None, opacity=None, colorspace=None, to=None, ocio_config=None,
          at=None, transform=None, progress=None, cancel=None, threads=0, timeout=0.0, errors=False):
    """The model's colour at points ((n, 3): x, y, z; more columns are ignored), as `hfx paint`
    colours vertices: an (n, 3) array (n, 4 with an opacity), in `to` (default sRGB; "Linear"
    in Blender's config). Points with runtime errors are magenta; errors=True also returns
    their count."""
    p = np.ascontiguousarray(np.asarray(points, dtype=np.float64)[:, :3])
    run = _Run(progress, cancel, threads, timeout)
    keep = []
    o = _paint_options(evaluator, color, opacity, colorspace, to, ocio_config, at, transform, False, keep)
    out = np.zeros((len(p), 4), dtype=np.float32)
    ch, err = C.c_int(), C.c_long()
    run.check(_lib.hfx_paint_points(evaluator._h, len(p), p.ctypes.data_as(C.POINTER(C.c_double)), C.byref(o),
                                    out.ctypes.data_as(C.POINTER(C.c_float)), C.byref(ch), C.byref(err),
                                    C.byref(run.run)), 'paint')
    colors = out.ravel()[:len(p) * ch.value].reshape(len(p), ch.value).copy()
    return (colors, err.value) if errors else colors


def paint_file(evaluator: Evaluator, input, output, color=None, opacity=None, colorspace=None, to=None,
               ocio_config=None, at=None, transform=None, float_colors=False, progress=None, cancel=None,
               threads=0, timeout=0.0) -> int:
    """Colours a mesh file's vertices (.ply, .obj, .off, .stl) and writes `output` (.ply or
    .obj), as `hfx paint`; returns the number of vertices with runtime errors."""
    run = _Run(progress, cancel, threads, timeout)
    keep = []
    o = _paint_options(evaluator, color, opacity, colorspace, to, ocio_config, at, transform, float_colors, keep)
    err = C.c_long()
    run.check(_lib.hfx_paint_file(evaluator._h, os.fspath(input).encode(), os.fspath(output).encode(), C.byref(o),
                                  C.byref(err), C.byref(run.run)), 'paint_file')
    return err.value


from . import farm  # noqa: E402  (hfx.farm.slurm uses the helpers above)

"""hfx: HyperFun models (constructive hypervolumes) from Python, over libhfx's C API.

Pure Python (ctypes) and numpy: it runs with Debian's /usr/bin/python3 and inside Blender.

    import hfx, numpy as np
    m = hfx.load("examples/drilled_block.hf")          # raises hfx.ModelError with every diagnostic
    print([o.name for o in m.objects])
    ev = m.compile("my_model", a=[])                    # an object for fixed a[]
    f, s = ev.eval(np.array([[0, 0, 0], [0, 0, 1.5]]))  # F (> 0 inside) and s[] per point
    img = ev.slice(256, 256, region=(-1.6, 1.6, -1.6, 1.6)).f
    hfx.pov_include(ev, "out/block.inc")                # what `hfx pov` writes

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
           'library_path', 'api_version']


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

    def compile(self, object: Optional[str] = None, a: Sequence[float] = (), s: Sequence[float] = ()):
        """The object (default: my_model, else the first) compiled for a[] (missing values: 0),
        with s[] starting at `s` at every point (missing: 0)."""
        i = self._index(object)
        av = (C.c_double * max(1, len(a)))(*[float(v) for v in a])
        sv = (C.c_double * max(1, len(s)))(*[float(v) for v in s])
        err = C.create_string_buffer(4096)
        h = _lib.hfx_evaluator_new(self._h, i, av, len(a), sv, len(s), err, len(err))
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

    def __init__(self, progress=None, cancel: Optional[CancelToken] = None, threads: int = 0):
        self.run = _capi.Run()
        _lib.hfx_run_init(C.byref(self.run))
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

    def bounds(self, at=None, progress=None, cancel=None, threads=0) -> Bounds:
        """The box around every point where F >= 0, found by interval culling in [-1000, 1000]^3;
        `at` gives the other coordinates (x[4..] of a 4-D model)."""
        run = _Run(progress, cancel, threads)
        o = _capi.BoundsOptions()
        _lib.hfx_bounds_options_init(C.byref(o))
        av, n = _doubles(at)
        o.at, o.at_count = av, n
        lo, hi, found = (C.c_double * 3)(), (C.c_double * 3)(), C.c_int()
        run.check(_lib.hfx_bounds(self._h, C.byref(o), lo, hi, C.byref(found), C.byref(run.run)), 'bounds')
        status = {_capi.BOUNDS_FOUND: 'found', _capi.BOUNDS_EMPTY: 'empty'}.get(found.value, 'unbounded')
        return Bounds(status, np.array(lo[:]), np.array(hi[:]))

    def slice(self, width=256, height=256, region=(-1.0, 1.0, -1.0, 1.0), axes=(0, 1), at=None,
              attributes=False, progress=None, cancel=None, threads=0) -> Slice:
        """F on a width x height grid of pixel centres over region (u0, u1, v0, v1) of the
        coordinates `axes` (0-based), the others at `at`; s[] too with attributes=True."""
        run = _Run(progress, cancel, threads)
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
                progress=None, cancel=None, threads=0) -> PovResult:
    """Writes a POV-Ray 3.7 include for the evaluator's object, as `hfx pov` does (see
    docs/povray.md): mode 'auto' | 'sdl' | 'df3'; box (x0, y0, z0, x1, y1, z1) or found;
    color: three 0-based s[] indices (default: s1..s3 when there are three or more; False:
    none); opacity: one index; `at` gives x[1..] values, fixing x[4..] at them."""
    modes = {'auto': _capi.POV_AUTO, 'sdl': _capi.POV_SDL, 'df3': _capi.POV_DF3}
    if mode not in modes:
        raise HfxError(f"pov_include: mode '{mode}' is not one of auto, sdl, df3")
    run = _Run(progress, cancel, threads)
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

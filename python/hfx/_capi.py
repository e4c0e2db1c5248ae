"""ctypes declarations of libhfx's C API (capi/include/hfx/hfx.h), and finding the library.

Internal: use the functions and classes of the `hfx` package instead.
"""
import ctypes as C
import ctypes.util
import os

API_VERSION = 2  # the hfx.h this module was written for (HFX_API_VERSION)

OK, FAILED, CANCELLED, INVALID = 0, 1, 2, 3
BOUNDS_FOUND, BOUNDS_EMPTY, BOUNDS_UNBOUNDED = 0, 1, 2
POV_AUTO, POV_SDL, POV_DF3 = 0, 1, 2

PROGRESS_FN = C.CFUNCTYPE(C.c_int, C.c_void_p, C.c_double, C.c_char_p)


class Run(C.Structure):
    _fields_ = [('size', C.c_size_t), ('progress', PROGRESS_FN), ('progress_user', C.c_void_p),
                ('cancel', C.c_void_p), ('threads', C.c_int), ('error', C.c_char_p), ('error_size', C.c_size_t),
                ('timeout', C.c_double)]


class BoundsOptions(C.Structure):
    _fields_ = [('size', C.c_size_t), ('at', C.POINTER(C.c_double)), ('at_count', C.c_int),
                ('search_lo', C.c_double * 3), ('search_hi', C.c_double * 3)]


class SliceOptions(C.Structure):
    _fields_ = [('size', C.c_size_t), ('width', C.c_int), ('height', C.c_int), ('u0', C.c_double),
                ('u1', C.c_double), ('v0', C.c_double), ('v1', C.c_double), ('axis_u', C.c_int), ('axis_v', C.c_int),
                ('at', C.POINTER(C.c_double)), ('at_count', C.c_int), ('attributes', C.c_int)]


class PovOptions(C.Structure):
    _fields_ = [('size', C.c_size_t), ('prefix', C.c_char_p), ('mode', C.c_int), ('has_box', C.c_int),
                ('box', C.c_double * 6), ('color', C.c_int * 3), ('opacity', C.c_int), ('colorspace', C.c_char_p),
                ('ocio_config', C.c_char_p), ('at', C.POINTER(C.c_double)), ('at_count', C.c_int),
                ('df3_res', C.c_int), ('gradient_res', C.c_int)]


class PovResult(C.Structure):
    _fields_ = [('size', C.c_size_t), ('mode', C.c_int), ('files', C.c_int), ('max_gradient', C.c_double),
                ('band', C.c_double), ('box', C.c_double * 6), ('errors', C.c_long), ('note', C.c_char * 512)]


class VdbOptions(C.Structure):
    _fields_ = [('size', C.c_size_t), ('res', C.c_int), ('voxel_size', C.c_double), ('has_box', C.c_int),
                ('box', C.c_double * 6), ('band', C.c_int), ('grids', C.c_char_p), ('maps', C.c_char_p),
                ('color_name', C.c_char_p), ('colorspace', C.c_char_p), ('target_colorspace', C.c_char_p),
                ('ocio_config', C.c_char_p), ('half', C.c_int), ('at', C.POINTER(C.c_double)), ('at_count', C.c_int),
                ('has_frames', C.c_int), ('frame_first', C.c_int), ('frame_last', C.c_int), ('t0', C.c_double),
                ('t1', C.c_double), ('tile_index', C.c_int), ('tile_count', C.c_int), ('resume', C.c_int),
                ('no_space_check', C.c_int), ('max_memory', C.c_double)]


class VdbResult(C.Structure):
    _fields_ = [('size', C.c_size_t), ('files', C.c_int), ('box', C.c_double * 6), ('voxel_size', C.c_double),
                ('points', C.c_int * 3), ('surface_voxels', C.c_long), ('errors', C.c_long), ('kept', C.c_int)]


class FarmOptions(C.Structure):
    _fields_ = [('size', C.c_size_t), ('hfx_binary', C.c_char_p), ('tiles', C.c_int), ('per_task', C.c_int),
                ('workdir', C.c_char_p), ('partition', C.c_char_p), ('account', C.c_char_p),
                ('job_name', C.c_char_p), ('cpus_per_task', C.c_int), ('merge_cpus', C.c_int),
                ('deadline_seconds', C.c_double), ('resume', C.c_int), ('dry_run', C.c_int)]


class FarmResult(C.Structure):
    _fields_ = [('size', C.c_size_t), ('bake_job', C.c_char * 32), ('merge_job', C.c_char * 32), ('items', C.c_int),
                ('tasks', C.c_int), ('merges', C.c_int), ('nothing_to_do', C.c_int), ('seconds', C.c_double),
                ('box', C.c_double * 6), ('bake_script', C.c_char * 1024), ('merge_script', C.c_char * 1024)]


class CompileLimits(C.Structure):
    _fields_ = [('size', C.c_size_t), ('loop_limit', C.c_uint64), ('max_compile_work', C.c_uint64),
                ('max_tape_size', C.c_uint64)]


class MeshOptions(C.Structure):
    _fields_ = [('size', C.c_size_t), ('res', C.c_int), ('voxel_size', C.c_double), ('has_box', C.c_int),
                ('box', C.c_double * 6), ('adaptivity', C.c_double), ('project', C.c_int), ('color', C.c_int * 3),
                ('opacity', C.c_int), ('colorspace', C.c_char_p), ('target_colorspace', C.c_char_p),
                ('ocio_config', C.c_char_p), ('float_colors', C.c_int), ('at', C.POINTER(C.c_double)),
                ('at_count', C.c_int), ('no_space_check', C.c_int), ('max_memory', C.c_double)]


class PaintOptions(C.Structure):
    _fields_ = [('size', C.c_size_t), ('color', C.c_int * 3), ('opacity', C.c_int), ('colorspace', C.c_char_p),
                ('target_colorspace', C.c_char_p), ('ocio_config', C.c_char_p), ('at', C.POINTER(C.c_double)),
                ('at_count', C.c_int), ('has_transform', C.c_int), ('transform', C.c_double * 12),
                ('float_colors', C.c_int)]


def _candidates():
    env = os.environ.get('HFX_LIBRARY')
    if env:
        yield env
    here = os.path.dirname(os.path.abspath(__file__))
    try:  # written by `cmake --install` beside the package (docs/install.md)
        from ._install_location import LIBRARY
        yield os.path.normpath(os.path.join(here, LIBRARY))
    except ImportError:
        pass
    for rel in ('_lib/libhfx.so.0', '_lib/libhfx.so',          # bundled (the Blender add-on's zip)
                '../../../libhfx.so.0', '../../../libhfx.so',  # installed: PREFIX/lib/python3/dist-packages/hfx
                '../../build/libhfx.so.0', '../../build/libhfx.so'):  # the source tree's build/
        yield os.path.normpath(os.path.join(here, rel))
    found = ctypes.util.find_library('hfx')
    if found:
        yield found


def _preload_bundled(folder):
    """The hfx libraries bundled beside a libhfx (the add-on's _lib/), loaded first in the
    order of _lib/order.txt (dependencies first), so that each finds the others by soname,
    whatever RUNPATH they were built with."""
    try:
        with open(os.path.join(folder, 'order.txt')) as f:
            names = [n.strip() for n in f if n.strip()]
    except OSError:
        return
    for name in names:
        if name.startswith('libhfx_'):
            C.CDLL(os.path.join(folder, name), mode=C.RTLD_GLOBAL)


def load_library():
    tried = []
    for path in _candidates():
        if os.path.sep in path and not os.path.exists(path):
            tried.append(path)
            continue
        try:
            if os.path.basename(os.path.dirname(path)) == '_lib':
                _preload_bundled(os.path.dirname(path))
            lib = C.CDLL(path)
        except OSError as e:
            tried.append(f'{path} ({e})')
            continue
        _declare(lib)
        if lib.hfx_api_version() < API_VERSION:
            tried.append(f'{path} (API version {lib.hfx_api_version()}, this package needs {API_VERSION})')
            continue
        return lib, path
    raise OSError('libhfx.so not found; build the hfx target, or set HFX_LIBRARY to its path. Tried: '
                  + '; '.join(tried))


def _declare(lib):
    d = C.POINTER(C.c_double)
    sigs = {
        'hfx_version_string': (C.c_char_p, []),
        'hfx_api_version': (C.c_int, []),
        'hfx_parse_text': (C.c_void_p, [C.c_char_p, C.c_char_p, C.c_size_t]),
        'hfx_parse_file': (C.c_void_p, [C.c_char_p]),
        'hfx_program_free': (None, [C.c_void_p]),
        'hfx_program_ok': (C.c_int, [C.c_void_p]),
        'hfx_program_diag_count': (C.c_int, [C.c_void_p]),
        'hfx_program_diag_text': (C.c_char_p, [C.c_void_p, C.c_int]),
        'hfx_program_diag_message': (C.c_char_p, [C.c_void_p, C.c_int]),
        'hfx_program_diag_severity': (C.c_int, [C.c_void_p, C.c_int]),
        'hfx_program_diag_line': (C.c_int, [C.c_void_p, C.c_int]),
        'hfx_program_diag_col': (C.c_int, [C.c_void_p, C.c_int]),
        'hfx_program_diagnostics': (C.c_char_p, [C.c_void_p]),
        'hfx_program_object_count': (C.c_int, [C.c_void_p]),
        'hfx_program_object_name': (C.c_char_p, [C.c_void_p, C.c_int]),
        'hfx_program_object_x_dim': (C.c_int, [C.c_void_p, C.c_int]),
        'hfx_program_object_a_dim': (C.c_int, [C.c_void_p, C.c_int]),
        'hfx_program_object_s_dim': (C.c_int, [C.c_void_p, C.c_int]),
        'hfx_program_default_object': (C.c_int, [C.c_void_p]),
        'hfx_program_find_object': (C.c_int, [C.c_void_p, C.c_char_p]),
        'hfx_evaluator_new': (C.c_void_p, [C.c_void_p, C.c_int, d, C.c_int, d, C.c_int, C.c_char_p, C.c_size_t]),
        'hfx_evaluator_new_in': (C.c_void_p, [C.c_void_p, C.c_int, d, C.c_int, d, C.c_int, C.c_char_p, C.c_char_p,
                                              C.c_void_p, C.c_char_p, C.c_size_t]),
        'hfx_compile_limits_init': (None, [C.c_void_p]),
        'hfx_evaluator_free': (None, [C.c_void_p]),
        'hfx_evaluator_x_dim': (C.c_int, [C.c_void_p]),
        'hfx_evaluator_a_dim': (C.c_int, [C.c_void_p]),
        'hfx_evaluator_s_dim': (C.c_int, [C.c_void_p]),
        'hfx_evaluator_object_name': (C.c_char_p, [C.c_void_p]),
        'hfx_evaluator_tape_size': (C.c_size_t, [C.c_void_p]),
        'hfx_eval': (C.c_int, [C.c_void_p, d, d, d, C.c_char_p, C.c_size_t]),
        'hfx_eval_batch': (C.c_long, [C.c_void_p, C.c_size_t, d, d, d, C.POINTER(C.c_uint8)]),
        'hfx_cancel_new': (C.c_void_p, []),
        'hfx_cancel_free': (None, [C.c_void_p]),
        'hfx_cancel_set': (None, [C.c_void_p]),
        'hfx_cancel_reset': (None, [C.c_void_p]),
        'hfx_cancel_is_set': (C.c_int, [C.c_void_p]),
        'hfx_run_init': (None, [C.POINTER(Run)]),
        'hfx_bounds_options_init': (None, [C.POINTER(BoundsOptions)]),
        'hfx_bounds': (C.c_int, [C.c_void_p, C.POINTER(BoundsOptions), d, d, C.POINTER(C.c_int), C.POINTER(Run)]),
        'hfx_slice_options_init': (None, [C.POINTER(SliceOptions)]),
        'hfx_slice': (C.c_int, [C.c_void_p, C.POINTER(SliceOptions), C.POINTER(C.c_float), C.POINTER(C.c_float),
                                C.POINTER(C.c_uint8), C.POINTER(C.c_long), C.POINTER(Run)]),
        'hfx_pov_options_init': (None, [C.POINTER(PovOptions)]),
        'hfx_pov_include': (C.c_int, [C.c_void_p, C.c_char_p, C.POINTER(PovOptions), C.POINTER(PovResult),
                                      C.POINTER(Run)]),
        'hfx_vdb_options_init': (None, [C.POINTER(VdbOptions)]),
        'hfx_bake_vdb': (C.c_int, [C.c_void_p, C.c_char_p, C.POINTER(VdbOptions), C.POINTER(VdbResult), C.POINTER(Run)]),
        'hfx_merge_vdb_tiles': (C.c_int, [C.POINTER(C.c_char_p), C.c_int, C.c_char_p, C.POINTER(Run)]),
        'hfx_farm_options_init': (None, [C.POINTER(FarmOptions)]),
        'hfx_farm_slurm': (C.c_int, [C.c_void_p, C.c_char_p, C.POINTER(VdbOptions), C.POINTER(FarmOptions),
                                     C.POINTER(FarmResult), C.POINTER(Run)]),
        'hfx_mesh_options_init': (None, [C.POINTER(MeshOptions)]),
        'hfx_make_mesh': (C.c_int, [C.c_void_p, C.c_char_p, C.POINTER(MeshOptions), C.POINTER(C.c_void_p),
                                    C.POINTER(Run)]),
        'hfx_mesh_free': (None, [C.c_void_p]),
        'hfx_mesh_point_count': (C.c_size_t, [C.c_void_p]),
        'hfx_mesh_points': (C.POINTER(C.c_float), [C.c_void_p]),
        'hfx_mesh_face_count': (C.c_size_t, [C.c_void_p]),
        'hfx_mesh_face_starts': (C.POINTER(C.c_uint32), [C.c_void_p]),
        'hfx_mesh_face_vertices': (C.POINTER(C.c_uint32), [C.c_void_p]),
        'hfx_mesh_triangle_count': (C.c_size_t, [C.c_void_p]),
        'hfx_mesh_triangles': (C.POINTER(C.c_uint32), [C.c_void_p]),
        'hfx_mesh_color_channels': (C.c_int, [C.c_void_p]),
        'hfx_mesh_colors': (C.POINTER(C.c_float), [C.c_void_p]),
        'hfx_paint_options_init': (None, [C.POINTER(PaintOptions)]),
        'hfx_paint_points': (C.c_int, [C.c_void_p, C.c_size_t, d, C.POINTER(PaintOptions), C.POINTER(C.c_float),
                                       C.POINTER(C.c_int), C.POINTER(C.c_long), C.POINTER(Run)]),
        'hfx_paint_file': (C.c_int, [C.c_void_p, C.c_char_p, C.c_char_p, C.POINTER(PaintOptions),
                                     C.POINTER(C.c_long), C.POINTER(Run)]),
    }
    for name, (res, args) in sigs.items():
        fn = getattr(lib, name)
        fn.restype = res
        fn.argtypes = args

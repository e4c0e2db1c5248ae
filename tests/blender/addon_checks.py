"""Checks of the hfx add-on inside headless Blender (run by addon.sh).

    blender -b --factory-startup --python addon_checks.py -- ZIP HFX SRC WORKDIR

Each check prints PASS or FAIL with what it measured; the last line counts them
("N passed, M failed") and the exit code is 1 when any failed."""
import os
import subprocess
import sys
import traceback

import bpy

argv = sys.argv[sys.argv.index('--') + 1:]
ZIP, HFX, SRC, WORK = argv[:4]
os.makedirs(WORK, exist_ok=True)
EX = os.path.join(SRC, 'examples')
results = []


def check(fn):
    try:
        fn()
        results.append((fn.__name__, None))
        print(f'PASS {fn.__name__}')
    except Exception as e:  # a failed check reports and the others still run
        results.append((fn.__name__, e))
        print(f'FAIL {fn.__name__}: {e}')
        traceback.print_exc()
    return fn


def hfx_eval(model, points, a=None):
    """`hfx eval` at points: [(f, [s...]) or None where it reports an error]."""
    args = [HFX, 'eval', model, '--points', '-'] + (['--a', ','.join(map(str, a))] if a else [])
    out = subprocess.run(args, input=''.join(' '.join(repr(float(v)) for v in p) + '\n' for p in points),
                         capture_output=True, text=True, check=True).stdout.splitlines()
    rows = []
    for line in out:
        if line.startswith('error'):
            rows.append(None)
        elif line.strip():
            v = [float(x) for x in line.split()]
            rows.append((v[0], v[1:]))
    return rows


def empty_scene():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.preferences.addon_enable(module='hfx_blender')


@check
def install_and_enable():
    bpy.ops.preferences.addon_install(filepath=ZIP, overwrite=True)
    bpy.ops.preferences.addon_enable(module='hfx_blender')
    import hfx_blender  # noqa: F401
    import hfx
    assert 'hfx_blender' in bpy.context.preferences.addons, 'not enabled'
    assert hfx.library_path.startswith(os.environ['BLENDER_USER_SCRIPTS']), hfx.library_path
    # Every hfx library in this process comes from the installed add-on, not the build tree.
    maps = {line.split()[-1] for line in open('/proc/self/maps') if 'libhfx' in line}
    assert maps and all(m.startswith(os.environ['BLENDER_USER_SCRIPTS']) for m in maps), maps
    assert hasattr(bpy.types.Object, 'hfx')
    assert hasattr(bpy.ops.import_scene, 'hyperfun')


@check
def syntax_error_reports_line_and_column_and_creates_nothing():
    empty_scene()
    bad = os.path.join(WORK, 'bad.hf')
    with open(bad, 'w') as f:
        f.write('my_model(x[3], a[1])\n{\n  my_model = x[1] +;\n}\n')
    before = len(bpy.data.objects)
    try:
        bpy.ops.import_scene.hyperfun(filepath=bad)
        raise AssertionError('the import did not fail')
    except RuntimeError as e:  # an operator's ERROR report becomes a RuntimeError in background mode
        assert 'bad.hf:3:' in str(e), str(e)
    assert len(bpy.data.objects) == before


@check
def text_block_run_moves_the_cursor_to_the_error():
    empty_scene()
    text = bpy.data.texts.new('broken.hf')
    text.from_string('my_model(x[3], a[1])\n{\n  q = 1;\n  my_model = x[1] * ;\n}\n')
    override = {'edit_text': text}
    from hfx_blender import engine
    try:
        engine.load_model(text.as_string(), text.name)
        raise AssertionError('no error')
    except engine.SourceError as e:
        from hfx_blender.ops import report_source_error

        class Op:
            def report(self, kind, msg):
                self.msg = msg
        op = Op()
        report_source_error(op, e, text)
        assert e.line == 4 and text.current_line_index == 3, (e.line, text.current_line_index)
        assert 'broken.hf:4:' in op.msg
    del override


passed = sum(1 for _, e in results if e is None)
failed = len(results) - passed
print(f'{passed} passed, {failed} failed')
sys.exit(1 if failed else 0)

#!/usr/bin/python3
"""Builds the installable add-on zip: hfx_blender/ with the hfx Python package and libhfx.

    make_zip.py OUT.zip ADDON_DIR PYTHON_PACKAGE_DIR LIBHFX_SO

The zip holds hfx_blender/*.py, hfx_blender/hfx/*.py and hfx_blender/hfx/_lib/ with
libhfx.so.0 and every libhfx_*.so it needs (found through their DT_NEEDED entries beside
it, under those names), so that Blender's Python loads them with ctypes, whatever Python
version it has (the package loads the bundled libhfx_* first: their RUNPATHs point at the
build tree).
Written atomically (a temporary file, then rename)."""
import os
import re
import subprocess
import sys
import zipfile


def needed(path):
    out = subprocess.run(['readelf', '-d', path], capture_output=True, text=True, check=True).stdout
    return re.findall(r'\(NEEDED\)\s+Shared library: \[(.*?)\]', out)


def hfx_libraries(lib):
    """{name the loader asks for: path} of lib (as libhfx.so.0) and the libhfx*.so libraries
    it needs, recursively, found under lib's folder."""
    folder = os.path.dirname(lib)
    found, todo = {}, [('libhfx.so.0', os.path.realpath(lib))]
    while todo:
        name, p = todo.pop()
        if name in found:
            continue
        found[name] = p
        for n in needed(p):
            if n.startswith('libhfx'):
                cand = os.path.join(folder, n)
                if not os.path.exists(cand):
                    hits = [os.path.join(r, n) for r, _, files in os.walk(folder) if n in files]
                    if not hits:
                        sys.exit(f'make_zip: {name} needs {n}, which is not under {folder}')
                    cand = hits[0]
                todo.append((n, os.path.realpath(cand)))
    return found


def load_order(libs):
    """The libraries' names with every library after the hfx libraries it needs."""
    deps = {name: [n for n in needed(path) if n in libs] for name, path in libs.items()}
    order, seen = [], set()

    def visit(name):
        if name in seen:
            return
        seen.add(name)
        for d in deps[name]:
            visit(d)
        order.append(name)
    for name in sorted(libs):
        visit(name)
    return order


def main():
    out, addon, package, lib = sys.argv[1:5]
    tmp = out + '.tmp'
    with zipfile.ZipFile(tmp, 'w', zipfile.ZIP_DEFLATED) as z:
        for name in sorted(os.listdir(addon)):
            if name.endswith('.py'):
                z.write(os.path.join(addon, name), f'hfx_blender/{name}')
        for name in sorted(os.listdir(package)):
            if name.endswith('.py'):
                z.write(os.path.join(package, name), f'hfx_blender/hfx/{name}')
        libs = hfx_libraries(lib)
        for name, path in sorted(libs.items()):  # under the names the loader asks for
            z.write(path, f'hfx_blender/hfx/_lib/{name}')
        # The load order, dependencies first: the package loads them so before libhfx.
        z.writestr('hfx_blender/hfx/_lib/order.txt', '\n'.join(load_order(libs)) + '\n')
    os.replace(tmp, out)
    print(f'make_zip: {out} ({len(libs)} libraries)')


main()

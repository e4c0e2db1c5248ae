#!/usr/bin/python3
"""`hfx slice prospero.vm --res 1024` against the compiled brute-force yardstick
(../shared/bench/vm2c.py, gcc -O2 -march=native), interleaved, in one run (issue 18):
the yardstick's loop seconds, hfx's sampling (`eval_ms` of --stats) on 1 and 2 threads and
the whole process (wall and CPU, from wait4). Medians of REPEAT. Beside them the machine's own
gain from a second thread on a job as short, in the same situation (right after a brute-force
run on one core): bench/two_threads.c, a plain arithmetic loop split between two threads. The PNG goes to OUT_DIR
(default /dev/shm, as in vdb_sphere_bench.py): on a disk, the atomic write's fsync of the file
and of its folder adds milliseconds of waiting that are neither start-up nor computing.

usage: bench/prospero_bench.py BUILD_DIR [--repeat R] [--out-dir DIR]
"""
import argparse, os, re, statistics, subprocess, tempfile, time

HERE = os.path.dirname(os.path.abspath(__file__))
SHARED = os.path.join(HERE, '..', '..', 'shared', 'bench')


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('build')
    ap.add_argument('--repeat', type=int, default=5)
    ap.add_argument('--out-dir', default='/dev/shm')
    args = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix='hfx_prospero_bench_')
    vm = os.path.join(SHARED, 'prospero.vm')
    c = os.path.join(tmp, 'p.c')
    with open(c, 'w') as f:
        subprocess.check_call(['/usr/bin/python3', os.path.join(SHARED, 'vm2c.py'), vm], stdout=f)
    brute = os.path.join(tmp, 'p')
    subprocess.check_call(['gcc', '-O2', '-march=native', c, '-o', brute, '-lm'])
    two = os.path.join(tmp, 'two_threads')
    subprocess.check_call(['gcc', '-O2', '-pthread', os.path.join(HERE, 'two_threads.c'), '-o', two])
    png = os.path.join(args.out_dir, f'hfx_prospero_bench_{os.getpid()}.png')
    runs = {'brute': [], 1: [], 2: [], 'loop': []}
    def brute_force():
        out = subprocess.run([brute, '1024'], capture_output=True, text=True, check=True).stdout.split()
        runs['brute'].append(float(out[1]) * 1000)

    # Each run follows a brute-force run (0.75-1.1 s on one core), so that every run finds the
    # machine in the same state: how soon an idle vCPU runs a thread again depends on what
    # ran just before (docs/PERFORMANCE.md, "Thread scaling").
    for _ in range(args.repeat):
        for t in (1, 2):
            brute_force()
            t0 = time.perf_counter()
            p = subprocess.Popen([os.path.join(args.build, 'hfx'), 'slice', vm, '--res', '1024', '--region', '-1,1,-1,1',
                                  '--stats', '--threads', str(t), '-o', png], stdout=subprocess.PIPE,
                                 stderr=subprocess.STDOUT, text=True)
            text = p.stdout.read()
            _, status, ru = os.wait4(p.pid, 0)
            wall = (time.perf_counter() - t0) * 1000
            m = dict(re.findall(r'(\w+)=([0-9.]+)', text))
            runs[t].append((float(m['eval_ms']), float(m['parse_ms']), wall, (ru.ru_utime + ru.ru_stime) * 1000))
        brute_force()
        one, both = map(float, subprocess.run([two], capture_output=True, text=True, check=True).stdout.split())
        runs['loop'].append(one / both)
    brute_ms = statistics.median(runs['brute'])
    print(f"brute force (compiled C, 1 thread): {brute_ms:.0f} ms")
    med = {}
    for t in (1, 2):
        med[t] = [statistics.median(r[i] for r in runs[t]) for i in range(4)]
        e, pm, w, cpu = med[t]
        print(f"hfx slice, {t} thread(s): sampling {e:.1f} ms (1/{brute_ms / e:.0f} of brute force), parse {pm:.1f} ms, "
              f"whole process {w:.0f} ms wall, {cpu:.0f} ms CPU")
    print(f"second thread: {med[1][0] / med[2][0]:.2f}x on the sampling, {med[1][2] / med[2][2]:.2f}x on the whole process; "
          f"a plain loop split in two threads: {statistics.median(runs['loop']):.2f}x "
          f"({', '.join(f'{g:.2f}' for g in sorted(runs['loop']))})")
    os.remove(png)


if __name__ == '__main__':
    main()

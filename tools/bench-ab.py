#!/usr/bin/env python3
"""Same-run A/B of two porient-bench binaries (issue 13: "no benchmark slower by more
than 3%, same-run A/B against the previous commit, pinned, alternating").

usage: tools/bench-ab.py BASE_BENCH NEW_BENCH [GROUP ...] [--rounds N] [--cpu C]

Runs BASE and NEW alternately (base, new, new, base, ...: the order flips every round so
that a slow drift of the shared machine hits both alike) N times per group, each pinned to
one core (taskset -c C) with one BLAS thread, and prints per benchmark the median over
the rounds of NEW/BASE of the per-run medians, with the range of the ratios. A ratio
above 1.03 is flagged. Exit status 0 (the verdict is for a human: a shared machine is noisy,
rerun a flagged line before believing it).

Build the base from the previous commit in a worktree, e.g.
    git worktree add /tmp/base HEAD~1 && meson setup /tmp/base/build /tmp/base \
        && ninja -C /tmp/base/build tools/porient-bench
    tools/bench-ab.py /tmp/base/build/tools/porient-bench build/tools/porient-bench robust
"""
import argparse
import os
import re
import shutil
import statistics
import subprocess
import sys

GROUPS = ['geometry', 'one_image', 'two_images', 'relative', 'robust', 'three_images',
          'distortion', 'homography', 'resection', 'resection.p3p', 'resection.pnp',
          'resection.ransac']
DEFAULT = GROUPS[:6]  # the newer groups (minutes for resection) only when asked for
LINE = re.compile(r'^(\S.*?)\s+([0-9.]+) ns\s+\[')


def run(bench, group, cpu):
    env = dict(os.environ, OPENBLAS_NUM_THREADS='1', OMP_NUM_THREADS='1')
    cmd = [bench, group]
    if cpu is not None and shutil.which('taskset'):
        cmd = ['taskset', '-c', str(cpu)] + cmd
    out = subprocess.run(cmd, env=env, check=True, stdout=subprocess.PIPE,
                         universal_newlines=True).stdout
    times = {}
    for line in out.splitlines():
        m = LINE.match(line)
        if m:
            times[m.group(1).strip()] = float(m.group(2))
    return times


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('base')
    ap.add_argument('new')
    ap.add_argument('groups', nargs='*')
    ap.add_argument('--rounds', type=int, default=3)
    ap.add_argument('--cpu', type=int, default=0)
    a = ap.parse_args()
    for g in a.groups:
        if g not in GROUPS:
            sys.exit(f"unknown group {g!r}: one of {', '.join(GROUPS)}")
    print(f"{'benchmark':<52} {'new/base':>8}  {'range':>13}")
    for g in a.groups or DEFAULT:
        ratios = {}
        order = []
        for r in range(a.rounds):
            pair = ('base', 'new') if r % 2 == 0 else ('new', 'base')
            t = {}
            for who in pair:
                t[who] = run(a.base if who == 'base' else a.new, g, a.cpu)
            for name, tb in t['base'].items():
                if name in t['new'] and tb > 0:
                    if name not in ratios:
                        ratios[name] = []
                        order.append(name)
                    ratios[name].append(t['new'][name] / tb)
        print(f"== {g}")
        for name in order:
            rs = ratios[name]
            med = statistics.median(rs)
            flag = '  SLOWER?' if med > 1.03 else ''
            print(f"{name[:52]:<52} {med:8.3f}  [{min(rs):5.3f}, {max(rs):5.3f}]{flag}")
    return 0


if __name__ == '__main__':
    sys.exit(main())

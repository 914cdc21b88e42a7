#!/bin/sh
# Worst-case stack use of every public function (issue 8): builds the static library with
# GCC's -fcallgraph-info=su (per-function frames, as -fstack-usage, plus the call graph)
# and adds up the deepest call chain below each po_* function. Calls into libc/libm (and
# LAPACK, when enabled) are outside the graph: their frames are not counted, and listed.
#
# usage: tools/stack-usage.sh [BUILDDIR [MESON-SETUP-OPTIONS...]]
#   default: build-stack with -Dlapack=disabled -Dmalloc=disabled -Dstdio=disabled
#   e.g.     tools/stack-usage.sh build-stack-m7 --cross-file cross/cortex-m7.txt \
#              -Dlapack=disabled -Dmalloc=disabled -Dstdio=disabled
# Prints one line per public function (bytes, chain) and the maximum; exits 1 if any
# function has a dynamic frame, recursion, or exceeds STACK_LIMIT bytes (default 16384).
set -eu
src=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-build-stack}
[ $# -gt 0 ] && shift
case $build in /*) ;; *) build=$src/$build ;; esac
if [ $# -eq 0 ]; then set -- -Dlapack=disabled -Dmalloc=disabled -Dstdio=disabled; fi
limit=${STACK_LIMIT:-16384}
if [ ! -d "$build" ]; then
  case " $* " in
    *" --cross-file "*)
      # -Dc_args would replace the cross file's c_args: add the flag with a second machine
      # file built on the constant `arch` of the files in cross/
      mkdir -p "$build.setup"
      printf "[built-in options]\nc_args = arch + ['-ffunction-sections', '-fdata-sections', '-fcallgraph-info=su']\n" \
        > "$build.setup/stack.txt"
      meson setup "$build" "$src" -Dtests=false -Dtools=false "$@" \
        --cross-file "$build.setup/stack.txt" >/dev/null ;;
    *)
      meson setup "$build" "$src" -Dtests=false -Dtools=false -Dc_args=-fcallgraph-info=su \
        "$@" >/dev/null ;;
  esac
fi
ninja -C "$build" src/libporient.a >/dev/null
python3 - "$build" "$src/src/porient.map" "$limit" <<'PY'
import glob, os, re, sys
build, mapfile, limit = sys.argv[1], sys.argv[2], int(sys.argv[3])
node_re = re.compile(r'node: \{ title: "([^"]*)" label: "([^"]*)"')
edge_re = re.compile(r'edge: \{ sourcename: "([^"]*)" targetname: "([^"]*)"')
frame, dynamic, calls, external = {}, set(), {}, set()
# each source once (both_libraries may compile it once for both, or once per library)
cis = {}
for ci in sorted(glob.glob(os.path.join(build, 'src', 'libporient*.p', '*.ci'))):
    cis.setdefault(os.path.basename(ci), ci)
for ci in cis.values():
    for line in open(ci, encoding='utf-8'):
        m = node_re.search(line)
        if m:
            title, label = m.groups()
            b = re.search(r'(\d+) bytes \(([a-z,]+)\)', label)
            if b:
                frame[title] = int(b.group(1))
                if 'dynamic' in b.group(2) and 'bounded' not in b.group(2):
                    dynamic.add(title)
            continue
        m = edge_re.search(line)
        if m:
            calls.setdefault(m.group(1), set()).add(m.group(2))
public = sorted(set(re.findall(r'\b(po_\w+);', open(mapfile, encoding='utf-8').read())))
memo, bad = {}, []
def depth(f, path=()):
    """(worst bytes, chain) below and including f"""
    if f in memo:
        return memo[f]
    if f in path:
        bad.append('recursion: ' + ' -> '.join(path + (f,)))
        return (0, [])
    if f not in frame:                 # outside the library: libc, libm, LAPACK
        external.add(f)
        return (0, [])
    best = (0, [])
    for g in calls.get(f, ()):
        d = depth(g, path + (f,))
        if d[0] > best[0]:
            best = d
    memo[f] = (frame[f] + best[0], [f] + best[1])
    return memo[f]
rows = []
for p in public:
    if p not in frame:
        continue                       # declared in the map but not built in this config
    rows.append((depth(p)[0], p, depth(p)[1]))
rows.sort(reverse=True)
short = lambda f: f.split(':')[-1]
for b, p, chain in rows:
    print('%7d  %-34s %s' % (b, p, ' > '.join('%s %d' % (short(f), frame[f]) for f in chain)))
if rows:
    print('max %d bytes (%s) over %d public functions' % (rows[0][0], rows[0][1], len(rows)))
for f in sorted(dynamic):
    bad.append('dynamic stack frame: ' + f)
for b, p, _ in rows:
    if b > limit:
        bad.append('%s needs %d bytes > %d' % (p, b, limit))
print('not counted (external):', ' '.join(sorted(short(f) for f in external)))
for x in bad:
    print('FAIL:', x)
sys.exit(1 if bad else 0)
PY

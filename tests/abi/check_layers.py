#!/usr/bin/env python3
"""Layering gate: every call between the objects of libporient, and every #include of the
sources, goes along an arrow of src/LAYERS (see its header for the format).

usage: check_layers.py NM LIBPORIENT.a SOURCE_ROOT

The calls are read from the objects (nm: a symbol one object leaves undefined and another
defines), so inline helpers and macros do not count, and static functions never cross a
file. An object is matched to its source by meson's object name (the path below src/ with /
turned into _, plus .o); an object without a source fails, as does a file in no part.
"""
import fnmatch
import glob
import os
import subprocess
import sys


def read_map(path):
    """{part: (may-call list, globs)} in file order; exits on a malformed line."""
    parts = {}
    with open(path) as f:
        for no, line in enumerate(f, 1):
            words = line.split('#', 1)[0].split()
            if not words:
                continue
            if len(words) < 3 or words[0] in parts:
                sys.exit(f"{path}:{no}: want NAME MAY-CALL FILES... once per part")
            deps = [] if words[1] == '-' else words[1].split(',')
            parts[words[0]] = (deps, words[2:])
    return parts


def closure(parts, errors):
    """{part: set of the parts it may call}; a cycle or an unknown name is an error."""
    reach = {}

    def visit(p, path):
        if p in reach:
            return reach[p]
        if p in path:
            errors.append("src/LAYERS: the arrows form a cycle " + " -> ".join(path + [p]))
            return set()
        out = set()
        for d in parts[p][0]:
            if d not in parts:
                errors.append(f"src/LAYERS: {p} may call {d}, which is no part")
                continue
            out |= {d} | visit(d, path + [p])
        reach[p] = out
        return out

    for p in parts:
        visit(p, [])
    return reach


def assign(root, parts, errors):
    """{file relative to root: part} for the sources and the public part headers."""
    files = sorted(os.path.relpath(f, root)
                   for pat in ('src/**/*.[ch]', 'include/porient/**/*.h')
                   for f in glob.glob(os.path.join(root, pat), recursive=True))
    owner = {}
    for p, (_, globs) in parts.items():
        for g in globs:
            hits = [f for f in files if fnmatch.fnmatchcase(f, g)]
            if not hits:
                errors.append(f"src/LAYERS: {p}'s {g} matches no file")
            for f in hits:
                if f in owner and owner[f] != p:
                    errors.append(f"{f} is in two parts, {owner[f]} and {p}")
                owner[f] = p
    for f in files:
        if f not in owner:
            errors.append(f"{f} is in no part of src/LAYERS")
    return owner


def symbols(nm, lib):
    """{object: (defined globals, undefined)} from nm's POSIX format of the archive."""
    out = subprocess.run([nm, '-A', '--format=posix', lib], check=True,
                         stdout=subprocess.PIPE, universal_newlines=True).stdout
    objs = {}
    for line in out.splitlines():
        head, _, rest = line.rpartition(']: ')
        if not head or '[' not in head:
            continue
        obj = head[head.rindex('[') + 1:]
        fields = rest.split()
        if len(fields) < 2:
            continue
        name, kind = fields[0], fields[1]
        d, u = objs.setdefault(obj, (set(), set()))
        if kind in 'Uwv':
            u.add(name)
        elif kind.isupper():
            d.add(name)
    return objs


def allowed(a, b, reach):
    return a == b or b in reach.get(a, set())


def why(a, b, reach):
    against = " (against the declared direction: %s may call %s)" % (b, a) \
        if a in reach.get(b, set()) else ""
    return f"{a} may not call {b}{against}"


def check_calls(objs, owner, reach, errors):
    """the arrows part -> part with their number of symbols, for the report"""
    src_of = {f[len('src/'):].replace('/', '_') + '.o': f
              for f in owner if f.startswith('src/') and f.endswith('.c')}
    definer = {}
    for obj, (d, _) in objs.items():
        for s in d:
            definer[s] = obj
    arrows = {}
    for obj in sorted(objs):
        if obj not in src_of:
            errors.append(f"object {obj} has no source under src/ (meson's object naming?)")
    for obj in sorted(o for o in objs if o in src_of):
        a = owner[src_of[obj]]
        for s in sorted(objs[obj][1]):
            if s not in definer or definer[s] not in src_of or definer[s] == obj:
                continue  # libc, libm, LAPACKE; or an object already reported
            b = owner[src_of[definer[s]]]
            if a == b:
                continue
            arrows[(a, b)] = arrows.get((a, b), 0) + 1
            if not allowed(a, b, reach):
                errors.append(f"{src_of[obj]} ({a}) calls {s}, defined in "
                              f"{src_of[definer[s]]} ({b}): {why(a, b, reach)}")
    return arrows


def check_includes(root, owner, reach, errors):
    n = 0
    folders = sorted(os.path.relpath(d, root) + '/'
                     for d in glob.glob(os.path.join(root, 'src', '*', '')))
    for f in sorted(x for x in owner if x.startswith('src/')):
        with open(os.path.join(root, f)) as src:
            for no, line in enumerate(src, 1):
                words = line.replace('#', ' # ', 1).split()
                if words[:2] != ['#', 'include'] or len(words) < 3 or words[2][0] != '"':
                    continue
                name = words[2].strip('"')
                # the include path of src/meson.build: src/ and every part folder
                cands = ([os.path.normpath(os.path.join(os.path.dirname(f), name)), 'src/' + name]
                         + [d + name for d in folders] + ['include/' + name])
                hit = next((c for c in cands if os.path.exists(os.path.join(root, c))), None)
                if hit is None:
                    errors.append(f"{f}:{no}: includes {name}, not found in src/ or include/")
                    continue
                n += 1
                a, b = owner[f], owner.get(hit)
                if b is None:
                    errors.append(f"{f}:{no}: includes {hit}, which is in no part (the "
                                  "umbrella? include the part headers)")
                elif not allowed(a, b, reach):
                    errors.append(f"{f}:{no} ({a}) includes {hit} ({b}): {why(a, b, reach)}")
    return n


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    nm, lib, root = sys.argv[1:]
    errors = []
    parts = read_map(os.path.join(root, 'src', 'LAYERS'))
    reach = closure(parts, errors)
    if errors:  # a broken map would only add noise below
        for e in errors:
            print("FAIL: " + e, file=sys.stderr)
        return 1
    owner = assign(root, parts, errors)
    arrows = check_calls(symbols(nm, lib), owner, reach, errors)
    includes = check_includes(root, owner, reach, errors)
    # the graph as built, so that a log shows the layering and not only a verdict
    for (a, b), k in sorted(arrows.items()):
        print(f"  {a} -> {b}: {k} symbol{'s' if k > 1 else ''}")
    if errors:
        for e in errors:
            print("FAIL: " + e, file=sys.stderr)
        return 1
    print(f"layers OK: {len(parts)} parts, {len(owner)} files, {len(arrows)} arrows between "
          f"parts over {sum(arrows.values())} symbols, {includes} includes, all along src/LAYERS")
    return 0


if __name__ == '__main__':
    sys.exit(main())

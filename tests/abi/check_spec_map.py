#!/usr/bin/env python3
"""Check docs/spec-map.md against the papers' numbering and the sources.

Fails when
 (a) a function named in the map is not defined in the file named with it,
 (b) a citation EN (n), DE (n), EN §x or DE §x in src/, include/, tools/, bindings/,
     tests/ or examples/ is not a row of the map, or a citation there is in an old form
     that names no paper ("spec §5", "eq. (3)", "German §3"),
 (c) an equation or section of the papers (the lists in the map's head) has no row, or a
     row says neither where it is implemented nor why not.

Usage: check_spec_map.py SOURCE_ROOT
"""
import re
import sys
from pathlib import Path

CITE_EQ = re.compile(r"\b(EN|DE) \((\d+)\)(?:[–-]\((\d+)\))?")
CITE_SEC = re.compile(r"\b(EN|DE) §(\d+(?:\.\d+)*)(?:[–-](\d+(?:\.\d+)*))?")
ROW = re.compile(r"^\|\s*(EN|DE) (\(\d+\)|§\d+(?:\.\d+)*)\s*\|(.*)\|\s*$")
HEAD = re.compile(r"^(Equations|Sections) (EN|DE): (.+)$")
# a reference that says neither which paper nor, for another paper, whose: "spec §5.2",
# "Spec eq. 3", "eq. (7)", "German §3.1", "English eq. (2)"
OLD_CITE = re.compile(r"\b(?:[Ss]pec(?: English| German)?|German|English)(?: text)? "
                      r"(?:eq\.? ?\(?\d|§\d)|(?<![\w&] )\b[Ee]q\. ?\(?\d")
NO_CODE = ("not implemented, because", "background, no code")


def expand(spec):
    """'1–7' -> 1..7 and '1, 2, 3.1' -> ['1', '2', '3.1'] (ranges only for integers)."""
    out = []
    for part in spec.split(","):
        part = part.strip().rstrip(".")
        m = re.fullmatch(r"(\d+)[–-](\d+)", part)
        if m:
            out += [str(i) for i in range(int(m.group(1)), int(m.group(2)) + 1)]
        elif part:
            out.append(part)
    return out


def definitions(path, cache={}):
    """Names of the functions defined (not declared) at column 0 of a C file."""
    if path not in cache:
        names = set()
        lines = path.read_text(encoding="utf-8").splitlines()
        for i, line in enumerate(lines):
            m = re.match(r"^[A-Za-z_][\w \t\*]*?\b([A-Za-z_]\w*)\s*\(", line)
            if not m or line.startswith(("typedef", "#")):
                continue
            # a definition: the parameter list closes without a ';' before the '{'
            j, text = i, line
            while ")" not in text and j + 1 < len(lines):
                j += 1
                text += lines[j]
            if not text.rstrip().endswith(";"):
                names.add(m.group(1))
        cache[path] = names
    return cache[path]


def parse_map(text):
    rows, lists = {}, {}
    for n, line in enumerate(text.splitlines(), 1):
        h = HEAD.match(line.strip())
        if h:
            kind = "(" if h.group(1) == "Equations" else "§"
            lists[(h.group(2), kind)] = expand(h.group(3))
        r = ROW.match(line)
        if r:
            ref = r.group(2)
            key = (r.group(1), ref[1:-1] if ref.startswith("(") else ref[1:],
                   "(" if ref.startswith("(") else "§")
            rows[key] = (n, r.group(3))
    return rows, lists


def check_cells(root, rows):
    errors = []
    for (paper, num, kind), (n, cells) in sorted(rows.items(), key=lambda kv: kv[1][0]):
        impl = re.split(r"(?<!\\)\|", cells)[-1]  # "\|" is a pipe inside a cell
        tokens = re.findall(r"`([^`]+)`", impl)
        current, named = None, 0
        for tok in tokens:
            if re.fullmatch(r"[\w./-]+\.(c|h)", tok):
                current = root / tok
                if not current.is_file():
                    errors.append(f"spec-map.md:{n}: no file {tok}")
                    current = None
            elif re.fullmatch(r"[A-Za-z_]\w*", tok) and current is not None:
                named += 1
                if tok not in definitions(current):
                    errors.append(f"spec-map.md:{n}: {tok} is not defined in "
                                  f"{current.relative_to(root)}")
        if named == 0 and not any(s in impl for s in NO_CODE):
            errors.append(f"spec-map.md:{n}: {paper} {num}: names no function and says "
                          f"neither 'not implemented, because' nor 'background, no code'")
    return errors


def check_lists(rows, lists):
    errors = []
    for paper in ("EN", "DE"):
        for kind in ("(", "§"):
            if (paper, kind) not in lists:
                errors.append(f"spec-map.md: no list of {paper} "
                              f"{'equations' if kind == '(' else 'sections'} in the head")
                continue
            for num in lists[(paper, kind)]:
                if (paper, num, kind) not in rows:
                    ref = f"({num})" if kind == "(" else f"§{num}"
                    errors.append(f"spec-map.md: {paper} {ref} of the papers has no row")
    return errors


def check_citations(root, rows):
    errors = []
    files = sorted(p for d in ("src", "include", "tools", "bindings", "tests", "examples")
                   for p in (root / d).rglob("*")
                   if p.suffix in (".c", ".h", ".map", ".py", ".cpp", ".hpp") and p.is_file()
                   and "data" not in p.relative_to(root).parts
                   and p.name != Path(__file__).name)  # its own examples of old forms
    for path in files:
        for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            if OLD_CITE.search(line):
                errors.append(f"{path.relative_to(root)}:{n}: a citation that names no paper "
                              f"({OLD_CITE.search(line).group(0)!r}): write EN (n), DE §x, ...")
            for rx, kind in ((CITE_EQ, "("), (CITE_SEC, "§")):
                for m in rx.finditer(line):
                    for num in filter(None, (m.group(2), m.group(3))):
                        if (m.group(1), num, kind) not in rows:
                            ref = f"({num})" if kind == "(" else f"§{num}"
                            errors.append(f"{path.relative_to(root)}:{n}: cites "
                                          f"{m.group(1)} {ref}, which is not in the map")
    return errors


def main():
    root = Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
    rows, lists = parse_map((root / "docs" / "spec-map.md").read_text(encoding="utf-8"))
    errors = check_lists(rows, lists) + check_cells(root, rows) + check_citations(root, rows)
    for e in errors:
        print(e)
    eqs = sum(1 for k in rows if k[2] == "(")
    print(f"spec-map: {eqs} equations, {len(rows) - eqs} sections, "
          f"{len(errors)} error(s)")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Regenerates bad/*.pcam from good.pcam: one file per rejection rule of the reader, and
bad/index.txt with "file expected_line" per line (read by tests/test_exchange.c)."""
import pathlib

here = pathlib.Path(__file__).resolve().parent
good = (here / "good.pcam").read_bytes()
L = good.split(b"\n")  # L[i] is line i + 1
P9 = L[8]


def edit(lineno, new):
    out = list(L)
    out[lineno - 1] = new
    return b"\n".join(out)


def insert(lineno, new):
    out = list(L)
    out.insert(lineno - 1, new)
    return b"\n".join(out)


def number(k, text):  # replace the k-th number (1-based) of line 9 (P of house.000)
    t = P9.split(b" ")
    t[k] = text
    return edit(9, b" ".join(t))


cases = {
    "empty": (b"", 1),
    "bad-magic": (edit(1, b"porient-camera 1.0"), 1),
    "magic-not-first": (insert(1, b"# comment first"), 1),
    "major-version": (edit(1, b"porient-cameras 2.0"), 1),
    "bad-version": (edit(1, b"porient-cameras 1"), 1),
    "bom": (b"\xef\xbb\xbf" + good, 1),
    "invalid-utf8": (edit(2, b"# caf\xe9"), 2),
    "overlong-utf8": (edit(2, b"# \xc0\xaf"), 2),
    "surrogate-utf8": (edit(2, b"# \xed\xa0\x80"), 2),
    "truncated-utf8": (good[:-1] + b"\xe2\x82", 18),
    "control-char": (edit(3, b"units\x0bunitless"), 3),
    "nul-byte": (edit(8, b"size 768\x00576"), 8),
    "c1-control": (edit(2, b"# \xc2\x85"), 2),
    "lone-cr": (edit(4, b"origin centre\rx"), 4),
    "long-line": (edit(2, b"#" + b"x" * 5000), 2),
    "nan": (number(3, b"nan"), 9),
    "inf": (number(3, b"-Inf"), 9),
    "hex-float": (number(1, b"0x1p3"), 9),
    "decimal-comma": (number(2, b"15,186"), 9),
    "trailing-point": (number(2, b"15."), 9),
    "leading-point": (number(2, b".5"), 9),
    "exponent-empty": (number(2, b"1e"), 9),
    "overflow": (number(2, b"1e999"), 9),
    "underflow": (number(2, b"1e-999"), 9),
    "number-too-long": (number(2, b"1." + b"0" * 80), 9),
    "p-too-few": (edit(9, b" ".join(P9.split(b" ")[:12])), 9),
    "p-too-many": (edit(9, P9 + b" 1"), 9),
    "p-rank-deficient": (edit(9, b"P 1 2 3 4 2 4 6 8 0 0 0 1"), 9),
    "p-singular-left": (edit(9, b"P 1 0 0 0 0 1 0 0 0 0 0 1"), 9),
    "missing-units": (edit(3, b"# no units"), 7),
    "missing-origin": (edit(4, b""), 7),
    "missing-yaxis": (edit(5, b""), 7),
    "duplicate-units": (insert(4, b"units m"), 4),
    "bad-units": (edit(3, b"units furlongs"), 3),
    "bad-origin": (edit(4, b"origin middle"), 4),
    "bad-yaxis": (edit(5, b"yaxis sideways"), 5),
    "unknown-header-key": (insert(5, b"datum WGS84"), 5),
    "unknown-image-key": (insert(9, b"focal 1000"), 9),
    "missing-size": (edit(8, b""), 7),
    "missing-P": (edit(9, b"# no P"), 7),
    "duplicate-P": (insert(10, P9), 10),
    "duplicate-size": (insert(9, b"size 768 576"), 9),
    "bad-size": (edit(8, b"size 768 -576"), 8),
    "size-half-zero": (edit(8, b"size 0 576"), 8),
    "duplicate-name": (edit(11, b"image house.000"), 11),
    "image-no-name": (edit(7, b"image"), 7),
    "image-two-names": (edit(7, b"image a b"), 7),
    "missing-end": (b"\n".join(L[:-2]), 17),
    "missing-end-no-newline": (b"\n".join(L[:-3]), 17),
    "text-after-end": (good + b"\nimage x", 20),
    "end-with-args": (edit(18, b"end now"), 18),
    "grid-missing-row": (edit(16, b""), 18),
    "grid-too-few-values": (edit(15, b"grid_row 0.5 -0.25 0 0 -0.5"), 15),
    "grid-row-alone": (insert(13, b"grid_row 1 2 3 4 5 6"), 13),
    "grid-extra-row": (insert(17, b"grid_row 1 2 3 4 5 6"), 17),
    "grid-too-small": (edit(14, b"grid 1 2 0 0 383.5 575"), 14),
    "grid-negative-spacing": (edit(14, b"grid 3 2 0 0 -383.5 575"), 14),
    "grid-bad-header": (edit(14, b"grid 3 2 0 0 383.5"), 14),
    "cov-asymmetric": (insert(10, b"cov " + b" ".join(
        [b"1" if i == 1 else b"0" for i in range(144)])), 10),
    "cov-too-few": (insert(10, b"cov 1 2 3"), 10),
    "krx-incomplete": (insert(10, b"K 1 0 0 0 1 0 0 0 1"), 7),
    "offset-count": (insert(4, b"offset 1 2"), 4),
}

bad = here / "bad"
bad.mkdir(exist_ok=True)
for old in bad.glob("*.pcam"):
    old.unlink()
index = []
for name, (data, line) in sorted(cases.items()):
    (bad / f"{name}.pcam").write_bytes(data)
    index.append(f"{name}.pcam {line}")
(bad / "index.txt").write_text("# file  expected line of the PO_EPARSE (make_bad.py)\n"
                               + "\n".join(index) + "\n")
print(len(cases), "bad cases")

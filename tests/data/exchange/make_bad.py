#!/usr/bin/env python3
"""Regenerates bad/*.pcam from good.pcam: one file per rejection rule of the reader, and
bad/index.txt with "file expected_line message_substring" per line (read by
tests/io/test_exchange.c and tests/python/test_exchange.py)."""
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
    # more spellings of the number rules
    "nan-capital": (number(3, b"NaN"), 9),
    "infinity": (number(4, b"+Infinity"), 9),
    "nan-payload": (number(5, b"nan(0x7ff)"), 9),
    "hex-upper": (number(1, b"-0X1.8P+3"), 9),
    "hex-int": (number(6, b"0x10"), 9),
    "decimal-comma-exp": (number(7, b"1,5e-3"), 9),
    "offset-nan": (insert(4, b"offset 1 nan 3"), 4),
    "grid-row-nan": (edit(15, b"grid_row 0.5 -0.25 0 nan -0.5 0.25"), 15),
    # counts and values
    "size-count": (edit(8, b"size 768"), 8),
    "size-not-integer": (edit(8, b"size 768.0 576"), 8),
    "krx-count": (insert(10, b"K 1 0 0 0 1 0 0 0"), 10),
    "grid-too-large": (edit(14, b"grid 65 2 0 0 383.5 575"), 14),
    "cov-negative-diagonal": (insert(10, b"cov " + b" ".join(
        [b"-1" if i == 0 else b"0" for i in range(144)])), 10),
    "version-three-parts": (edit(1, b"porient-cameras 1.0.1"), 1),
    "name-too-long": (edit(7, b"image " + b"a" * 256), 7),
    # duplicates
    "duplicate-offset": (insert(4, b"offset 1 2 3\noffset 1 2 3"), 5),
    "duplicate-origin": (insert(5, b"origin corner"), 5),
    "duplicate-yaxis": (insert(6, b"yaxis up"), 6),
    "duplicate-name-later": (insert(18, b"image house.000\nsize 768 576\n" + P9), 18),
    # text layer
    "del-char": (edit(2, b"# \x7f"), 2),
    "long-line-by-one": (edit(2, b"#" + b"x" * 4096), 2),
    "beyond-10ffff-utf8": (edit(2, b"# \xf4\x90\x80\x80"), 2),
    "stray-continuation-utf8": (edit(2, b"# \x80"), 2),
    # truncation
    "missing-end-in-grid": (b"\n".join(L[:15]), 16),
    "truncated-mid-number": (b"\n".join(L[:12]) + b"\n" + L[12][:60], 13),
    "no-images-missing-origin": (b"porient-cameras 1.0\nunits m\nend\n", 3),
}

# the reason each file is refused: a substring of the reader's message
why = {
    "empty": "first line", "bad-magic": "first line", "magic-not-first": "first line",
    "major-version": "unknown major version 2", "bad-version": "bad version",
    "version-three-parts": "bad version", "bom": "byte-order mark",
    "invalid-utf8": "invalid UTF-8", "overlong-utf8": "invalid UTF-8",
    "surrogate-utf8": "invalid UTF-8", "truncated-utf8": "invalid UTF-8",
    "beyond-10ffff-utf8": "invalid UTF-8", "stray-continuation-utf8": "invalid UTF-8",
    "control-char": "control character 0x0B", "nul-byte": "control character 0x00",
    "del-char": "control character 0x7F", "c1-control": "control character U+0085",
    "lone-cr": "control character 0x0D", "long-line": "line longer than 4096",
    "long-line-by-one": "line longer than 4096",
    "nan": "NaN or Inf", "inf": "NaN or Inf", "nan-capital": "NaN or Inf",
    "infinity": "NaN or Inf", "nan-payload": "NaN or Inf", "offset-nan": "NaN or Inf",
    "grid-row-nan": "NaN or Inf", "hex-float": "hexadecimal", "hex-upper": "hexadecimal",
    "hex-int": "hexadecimal", "decimal-comma": "decimal comma",
    "decimal-comma-exp": "decimal comma", "trailing-point": "not a number",
    "leading-point": "not a number", "exponent-empty": "not a number",
    "overflow": "out of the range", "underflow": "out of the range",
    "number-too-long": "longer than 64", "p-too-few": "P: expected 12 numbers, found 11",
    "p-too-many": "P: expected 12 numbers, found 13", "p-rank-deficient": "rank-deficient",
    "p-singular-left": "singular left", "missing-units": "missing header key 'units'",
    "missing-origin": "missing header key 'origin'",
    "missing-yaxis": "missing header key 'yaxis'",
    "no-images-missing-origin": "missing header key 'origin'",
    "duplicate-units": "duplicate key 'units'", "duplicate-offset": "duplicate key 'offset'",
    "duplicate-origin": "duplicate key 'origin'", "duplicate-yaxis": "duplicate key 'yaxis'",
    "bad-units": "units: one of", "bad-origin": "origin: one of", "bad-yaxis": "yaxis: down",
    "unknown-header-key": "unknown key 'datum'", "unknown-image-key": "unknown key 'focal'",
    "missing-size": "missing key 'size'", "missing-P": "missing key 'P'",
    "duplicate-P": "duplicate key 'P'", "duplicate-size": "duplicate key 'size'",
    "bad-size": "size: not a non-negative integer",
    "size-not-integer": "size: not a non-negative integer",
    "size-count": "size: expected", "size-half-zero": "both or neither zero",
    "duplicate-name": "duplicate image name 'house.000'",
    "duplicate-name-later": "duplicate image name 'house.000'",
    "image-no-name": "image: expected", "image-two-names": "image: expected",
    "name-too-long": "image: expected", "missing-end": "missing end marker",
    "missing-end-no-newline": "missing end marker", "text-after-end": "text after the end",
    "end-with-args": "nothing may follow", "grid-missing-row": "expected grid_row 2 of 2",
    "missing-end-in-grid": "expected grid_row 2 of 2",
    "grid-too-few-values": "grid_row: expected 6 numbers, found 5",
    "grid-row-alone": "grid_row without grid", "grid-extra-row": "grid_row without grid",
    "grid-too-small": "nx and ny must be 2", "grid-too-large": "nx and ny must be 2",
    "grid-negative-spacing": "dx and dy must be positive", "grid-bad-header": "grid: expected",
    "cov-asymmetric": "not symmetric", "cov-negative-diagonal": "non-negative diagonal",
    "cov-too-few": "cov: expected 144 numbers, found 3",
    "krx-incomplete": "K, R and X0 go together", "krx-count": "K: expected 9 numbers, found 8",
    "offset-count": "offset: expected 3 numbers, found 2",
    "truncated-mid-number": "P: expected 12 numbers, found 3",
}
assert set(why) == set(cases), set(why) ^ set(cases)

bad = here / "bad"
bad.mkdir(exist_ok=True)
for old in bad.glob("*.pcam"):
    old.unlink()
index = []
for name, (data, line) in sorted(cases.items()):
    (bad / f"{name}.pcam").write_bytes(data)
    index.append(f"{name}.pcam {line} {why[name]}")
(bad / "index.txt").write_text("# file, expected line of the PO_EPARSE, a substring of its "
                               "message (make_bad.py)\n"
                               + "\n".join(index) + "\n")
print(len(cases), "bad cases")

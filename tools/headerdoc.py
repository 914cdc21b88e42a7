"""The doc comments of porient's public headers, read once for every generated document.

tools/gen-man.py (the man pages) and tools/doxygen-filter.py (the HTML reference) both read
the headers through this module, so that the two cannot disagree about what documents
what. Standard library only.

A header is read as a sequence of blocks in source order:
  - Text: a comment that documents no declaration (the file comment, a section banner
    `/* ---- EN §3.1: projection of points ---- */`, a free paragraph);
  - Entry: a comment followed, without a blank line, by the declarations it documents (one
    or several: `po_refine_fundamental` … `po_refine_trifocal` share one comment), or
    declarations without a comment (those then have none: check() reports a function so).
Both `/*` and `/**` comments count (the headers use `/**` mostly, `/*` for a few groups).
The include guard, `extern "C"`, `#include` lines and common.h's PO_API definition are not
blocks.
"""

import os
import re

HEADER_ORDER = ['common.h']


class Text:
    def __init__(self, lines, banner):
        self.banner = banner    # a section title (`---- … ----`), else None
        self.lines = text_lines(lines)  # the text, without comment markers and rules


class Decl:
    def __init__(self, kind, name, code):
        self.kind = kind        # 'function', 'type', 'macro', 'other'
        self.name = name
        self.code = code        # the declaration's source lines (PO_API dropped)


class Entry:
    def __init__(self, comment, code):
        self.comment = comment  # text lines of the documenting comment, or []
        self.code = code        # the source lines of the declarations, as written
        self.decls = parse_decls(code)

    def functions(self):
        return [d for d in self.decls if d.kind == 'function']


class Header:
    def __init__(self, name, path, blocks):
        self.name = name        # 'one_image.h'
        self.path = path
        self.blocks = blocks

    @property
    def group(self):
        return self.name[:-2]   # 'one_image'

    def file_comment(self):
        return self.blocks[0].lines if self.blocks and isinstance(self.blocks[0], Text) else []

    def entries(self):
        return [b for b in self.blocks if isinstance(b, Entry)]

    def functions(self):
        return [(d, e) for e in self.entries() for d in e.functions()]


def comment_lines(raw):
    """The text of a comment given as its source lines: markers and the ` * ` margin gone,
    the relative indentation kept (the headers align parameter tables with it)."""
    text = '\n'.join(raw).strip()
    text = re.sub(r'^/\*+', '', text)
    text = re.sub(r'\*+/$', '', text)
    out = []
    for ln in text.split('\n'):
        m = re.match(r'^\s*\* ?(.*)$', ln)
        if m and not ln.lstrip().startswith('*/'):
            ln = m.group(1)
        out.append(ln.rstrip())
    while out and not out[0].strip():
        out.pop(0)
    while out and not out[-1].strip():
        out.pop()
    # a one-line comment has no margin: strip it
    if len(out) == 1:
        out[0] = out[0].strip()
    # the text of the first line follows `/**` directly: drop its leading blank
    elif out:
        out[0] = out[0].strip()
    return out


RULE = re.compile(r'\s*-{3,}\s*')


def banner_title(lines):
    """`---- EN §3.1: projection ----` (one line), or the text between two dash rules (its
    first sentence); else None."""
    if len(lines) == 1:
        m = re.fullmatch(r'\s*-{3,}\s*(.*?)\s*-*\s*', lines[0])
        if m and m.group(1):
            return m.group(1)
        return None
    if len(lines) > 2 and RULE.fullmatch(lines[0]) and RULE.fullmatch(lines[-1]):
        return brief(lines[1:-1])
    return None


def text_lines(lines):
    """A text block's lines without its dash rules and without a one-line banner."""
    if len(lines) == 1 and banner_title(lines):
        return []
    return [ln for ln in lines if not RULE.fullmatch(ln)]


SKIP = re.compile(r'^\s*(#\s*(ifndef|endif)\b|#\s*define\s+PORIENT_\w+_H\b|#\s*include\b|'
                  r'#\s*ifdef\s+__cplusplus|extern\s+"C"\s*\{|\}\s*$)')


def complete(code):
    """Whether the code lines end where a declaration ends (outside braces and comments)."""
    joined = '\n'.join(code)
    if joined.count('/*') > joined.count('*/'):
        return False
    bare = strip_comments(joined).rstrip()
    if bare.count('{') != bare.count('}'):
        return False
    last = bare.split('\n')[-1].strip()
    return bare.endswith(';') or (last.startswith('#') and not last.endswith('\\'))


def read_header(path):
    name = os.path.basename(path)
    with open(path, encoding='utf-8') as f:
        src = f.read().split('\n')
    blocks = []
    i, n = 0, len(src)
    pending = None          # the text of a comment not yet attached
    code = []

    def flush():
        nonlocal pending, code
        if code:
            blocks.append(Entry(pending or [], code))
        elif pending is not None:
            blocks.append(Text(pending, banner_title(pending)))
        pending, code = None, []

    while i < n:
        ln = src[i]
        s = ln.strip()
        # common.h's definition of PO_API: not part of the documented API
        if re.match(r'#\s*if\s+defined\(_WIN32\)', s):
            while i < n and not src[i].strip().startswith('#endif'):
                i += 1
            i += 1
            continue
        if code and not complete(code):
            code.append(ln)         # inside a declaration (a struct, a long prototype)
            i += 1
            continue
        if s.startswith('/*'):
            raw = [ln]
            while '*/' not in src[i]:
                i += 1
                raw.append(src[i])
            i += 1
            flush()
            pending = comment_lines(raw)
            # a comment followed by a blank line documents nothing after it
            if i >= n or not src[i].strip():
                flush()
            continue
        if not s or SKIP.match(ln):
            flush()
            i += 1
            continue
        code.append(ln)
        i += 1
    flush()
    return Header(name, path, blocks)


def read_headers(incdir):
    """The headers of INCDIR/porient, common.h first, then by name."""
    d = os.path.join(incdir, 'porient')
    names = sorted((x for x in os.listdir(d) if x.endswith('.h')),
                   key=lambda x: (x not in HEADER_ORDER, x))
    return [read_header(os.path.join(d, x)) for x in names]


def strip_comments(s):
    return re.sub(r'/\*.*?\*/', ' ', s, flags=re.S)


def parse_decls(code):
    """The declarations of an entry's source lines, each with the lines that hold it."""
    decls = []
    cur = []
    for ln in code:
        cur.append(ln)
        if not complete(cur):
            continue
        bare = strip_comments('\n'.join(cur)).strip()
        if not bare:
            continue            # a comment line between declarations: kept with the next
        m = re.match(r'#\s*define\s+(\w+)', bare)
        decls.append(Decl('macro', m.group(1), cur) if m else make_decl(cur, bare))
        cur = []
    if cur:
        decls.append(Decl('other', '', cur))
    return decls


def make_decl(lines, bare):
    flat = ' '.join(bare.split())
    if flat.startswith('PO_API '):
        m = re.search(r'(\w+)\s*\(', flat)
        code = [re.sub(r'^PO_API ', '', lines[0])] + [dedent(x, 7) for x in lines[1:]]
        return Decl('function', m.group(1), code)
    if flat.startswith('typedef') or flat.startswith('enum') or flat.startswith('struct'):
        m = re.search(r'(\w+)\s*;$', flat) if flat.startswith('typedef') else \
            re.match(r'(?:enum|struct)\s+(\w+)', flat)
        return Decl('type', m.group(1) if m else '', lines)
    return Decl('other', '', lines)


def dedent(line, k):
    return line[k:] if line[:k].strip() == '' else line.lstrip()


def brief(lines):
    """The first sentence of a comment, on one line: the NAME line of a man page, the
    brief of Doxygen. A sentence ends at a full stop followed by a blank or at the end of
    the first paragraph."""
    para = []
    for ln in lines:
        if not ln.strip():
            break
        para.append(ln.strip())
    text = ' '.join(para)
    m = re.search(r'\.(\s|$)', text)
    first = text[:m.start()] if m else text
    # a sentence that runs on into a parameter table or a returns clause: cut it there
    first = re.split(r'\s+returns\s+PO_', first)[0]
    return first.strip().rstrip(':;,')


def api_functions(incdir):
    """Every PO_API function name of the headers, by a plain scan independent of the
    parser above (the gate of tests: a name the parser missed is reported)."""
    names = []
    d = os.path.join(incdir, 'porient')
    for x in sorted(os.listdir(d)):
        if x.endswith('.h'):
            with open(os.path.join(d, x), encoding='utf-8') as f:
                text = strip_comments(f.read())
            names += re.findall(r'^\s*PO_API\s[^;(]*?\b(\w+)\s*\(', text, re.M)
    return names

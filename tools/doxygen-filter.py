#!/usr/bin/env python3
"""Doxygen's INPUT_FILTER for porient's public headers (docs/Doxyfile.in).

usage: doxygen-filter.py HEADER        (writes the header as Doxygen should read it)

The headers are written for C programmers, in plain-text comments laid out by hand
(aligned parameter tables, `/*` comments documenting a group of functions); this filter
hands Doxygen the same text through tools/headerdoc.py, the reader gen-man.py uses for the
man pages, so that the HTML reference and the man pages document the same things:
  - the file comment becomes the file's documentation (@file), so that its functions,
    types and macros are listed;
  - each entry's comment becomes the documentation of its declarations: a brief (the first
    sentence) and the comment as written, preformatted; a comment shared by several
    declarations documents each of them (a member group, DISTRIBUTE_GROUP_DOC);
  - a trailing comment on a struct member, an enumerator or a macro documents it (`/**<`);
    a member without one is described in its struct's comment, and says so;
  - section banners become Doxygen sections of the file's documentation.
Standard library only.
"""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import headerdoc  # noqa: E402


def esc(text):
    """Text in which Doxygen sees no commands, HTML, entities or list items."""
    text = re.sub(r'([\\@&$#<>%"])', r'\\\1', text)
    return re.sub(r'^(\s*)([-+*])', r'\1\\\2', text)


def split_members(ln):
    """`int a, b[2]; /* c */` as `int a; /* c */ int b[2]; /* c */`: Doxygen gives a
    trailing comment to the last of several declarators only."""
    m = re.match(r'^(\s*)([A-Za-z_][\w ]*?[\w*])\s+(\**\w+(?:\[\w+\])?(?:\s*,\s*\**\w+'
                 r'(?:\[\w+\])?)+)\s*;(.*)$', ln)
    if not m or m.group(2).startswith(('return', 'typedef')):
        return [ln]
    ind, typ, names, rest = m.groups()
    return ['%s%s %s;%s' % (ind, typ, n.strip(), rest) for n in names.split(',')]


def doc(lines, brief=True):
    out = []
    if brief:
        b = headerdoc.brief(lines)
        if b:
            out.append('@brief ' + esc(b) + '.')
    if lines:
        out += ['', '<pre>'] + [esc(ln) for ln in lines] + ['</pre>']
    return '/**\n' + '\n'.join(' * ' + ln if ln else ' *' for ln in out) + '\n */'


def member_docs(code, owner):
    """The code with its trailing comments as member documentation (`/**<`) and a note on
    the members that have none."""
    text = '\n'.join(x for ln in code for x in split_members(ln))
    # trailing comments after a member, an enumerator or a macro value
    text = re.sub(r'([;,)]|\w)([ \t]+)/\*(?!\*)', r'\1\2/**<', text)
    text = re.sub(r'(\{\s*)/\*(?!\*)', r'\1/**<', text)
    out = []
    for ln in text.split('\n'):
        bare = headerdoc.strip_comments(ln).strip()
        if (owner and re.search(r'[\w\])]\s*;$', bare) and '/**<' not in ln
                and not bare.startswith('typedef') and not bare.startswith('}')):
            ln += ' /**< described in the comment of @ref %s */' % owner
        elif (owner and re.fullmatch(r'\w+\s*(=\s*[^,]+)?,?', bare) and '/**<' not in ln):
            ln += ' /**< described in the comment of @ref %s */' % owner
        out.append(ln)
    # a standalone comment line inside a struct is not a member's
    return [re.sub(r'^(\s*)/\*\*<', r'\1/*', ln) for ln in out]


def convert(h):
    out = []
    fc = h.file_comment()
    out.append('/**\n * @file porient/%s\n * @brief %s.\n *\n * <pre>\n%s\n * </pre>\n */'
               % (h.name, esc(headerdoc.brief(fc)),
                  '\n'.join(' * ' + esc(ln) if ln else ' *' for ln in fc)))
    blocks = h.blocks[1:] if fc else h.blocks
    for b in blocks:
        if isinstance(b, headerdoc.Text):
            if b.lines:
                out.append('/* %s */' % ' '.join(b.lines).replace('*/', '* /'))
            continue
        names = [d for d in b.decls if d.kind != 'other']
        owner = next((d.name for d in names if d.kind == 'type'), None)
        code = member_docs(b.code, owner) if owner or any(d.kind == 'macro' for d in names) \
            else b.code
        code = [re.sub(r'^(\s*)PO_API\s+', r'\1', ln) for ln in code]
        if not b.comment:
            out.append('\n'.join(code))
        elif len(names) > 1:
            out.append('/** @{ */\n' + doc(b.comment) + '\n' + '\n'.join(code) + '\n/** @} */')
        else:
            out.append(doc(b.comment) + '\n' + '\n'.join(code))
    return '\n\n'.join(out) + '\n'


def main(argv):
    if len(argv) != 1:
        sys.exit(__doc__)
    path = argv[0]
    if os.path.basename(path) == 'porient.h':
        # the umbrella header: its comment is the main page, with the list of the headers
        h = headerdoc.read_header(path)
        fc = h.file_comment()
        sys.stdout.write('/**\n * @mainpage porient\n *\n * <pre>\n%s\n * </pre>\n *\n'
                         ' * The headers, each with its conventions, functions, types and macros,\n'
                         ' * are listed under Files; porient.h includes them all.\n */\n'
                         % '\n'.join(' * ' + esc(ln) if ln else ' *' for ln in fc))
        return 0
    sys.stdout.write(convert(headerdoc.read_header(path)))
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))

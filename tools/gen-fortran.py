#!/usr/bin/env python3
"""Generate the Fortran module `porient` (ISO_C_BINDING interfaces) from the public headers.

usage: gen-fortran.py INCLUDEDIR OUTPUT.f90

Every PO_API function of include/porient/*.h gets an interface with its C doc comment, and
each array argument a plain statement of its memory layout: the C library stores matrices
row-major, so a C r×c matrix is the Fortran array (c, r) (element (j, i) is the C entry in
row i, column j), or a flat (r*c) vector. The build runs this script (bindings/fortran), so
the module follows the headers; functions it cannot bind are listed in the output as
comments, never dropped silently. Standard library only.
"""
import os
import re
import sys

SCALAR = {  # C type of a value argument or pointee -> Fortran type
    'double': 'real(c_double)', 'float': 'real(c_float)',
    'int': 'integer(c_int)', 'unsigned': 'integer(c_int)', 'unsigned int': 'integer(c_int)',
    'long': 'integer(c_long)', 'unsigned long': 'integer(c_long)',
    'long long': 'integer(c_long_long)', 'unsigned long long': 'integer(c_long_long)',
    'size_t': 'integer(c_size_t)', 'int32_t': 'integer(c_int32_t)',
    'uint32_t': 'integer(c_int32_t)', 'int64_t': 'integer(c_int64_t)',
    'uint64_t': 'integer(c_int64_t)', 'char': 'character(kind=c_char)',
    'unsigned char': 'integer(c_signed_char)', 'signed char': 'integer(c_signed_char)',
}
KINDS = ['c_int', 'c_size_t', 'c_double', 'c_float', 'c_long', 'c_long_long', 'c_int32_t',
         'c_int64_t', 'c_signed_char', 'c_char', 'c_ptr', 'c_funptr', 'c_null_char', 'c_null_ptr',
         'c_associated', 'c_f_pointer']
HEADER_ORDER = ['common.h']
# non-const pointers whose doc does not show that they are arrays (default: a scalar output)
ARRAYS = {('po_normalize', 'v'), ('po_robust_refine', 'model_inout')}


def strip_comments(s):
    return re.sub(r'/\*.*?\*/', ' ', s, flags=re.S)


def read_headers(incdir):
    d = os.path.join(incdir, 'porient')
    names = sorted(os.listdir(d), key=lambda n: (n not in HEADER_ORDER, n))
    return [(n, open(os.path.join(d, n), encoding='utf-8').read())
            for n in names if n.endswith('.h')]


def constants(text, enums):
    """(name, value) of the integer enumerators and #defines named PO_*."""
    out = []
    body = strip_comments(text)
    for m in re.finditer(r'typedef\s+enum\s+(\w+)?\s*\{(.*?)\}\s*(\w+)\s*;', body, re.S):
        enums.add(m.group(3))
        if m.group(1):
            enums.add('enum ' + m.group(1))
        nxt = 0
        for item in m.group(2).split(','):
            item = item.strip()
            if not item:
                continue
            mm = re.match(r'(\w+)\s*(?:=\s*(.+))?$', item, re.S)
            if not mm:
                continue
            val = c_int_value(mm.group(2)) if mm.group(2) else nxt
            if val is None:
                continue
            out.append((mm.group(1), val))
            nxt = val + 1
    for m in re.finditer(r'^\s*#\s*define\s+(PO_\w+)\s+(.+?)\s*$', body, re.M):
        val = c_int_value(m.group(2))
        if val is not None:
            out.append((m.group(1), val))
    return out


def c_int_value(expr):
    e = expr.strip()
    while e.startswith('(') and e.endswith(')'):
        e = e[1:-1].strip()
    m = re.fullmatch(r'(-?)(0[xX][0-9a-fA-F]+|\d+)[uUlL]*', e)
    if m:
        return int(m.group(1) + m.group(2), 0)
    m = re.fullmatch(r'(\d+)[uUlL]*\s*<<\s*(\d+)', e)
    if m:
        return int(m.group(1)) << int(m.group(2))
    return None


def declarations(text):
    """(doc, declaration) for every PO_API declaration, doc the comment just above it."""
    lines = text.split('\n')
    out, i, doc, doc_end = [], 0, '', -2
    while i < len(lines):
        line = lines[i]
        if line.lstrip().startswith('/*'):
            start = i
            while '*/' not in lines[i]:
                i += 1
            doc, doc_end = '\n'.join(lines[start:i + 1]), i
            i += 1
            continue
        if line.lstrip().startswith('PO_API'):
            start = i
            decl = line
            while ';' not in decl:
                i += 1
                decl += ' ' + lines[i].strip()
            out.append((doc if doc_end == start - 1 else '', strip_comments(decl)))
        i += 1
    return out


def split_params(s):
    parts, depth, cur = [], 0, ''
    for ch in s:
        if ch == '(':
            depth += 1
        elif ch == ')':
            depth -= 1
        if ch == ',' and depth == 0:
            parts.append(cur.strip())
            cur = ''
        else:
            cur += ch
    if cur.strip():
        parts.append(cur.strip())
    return parts


def parse_decl(decl):
    decl = re.sub(r'\s+', ' ', decl.replace('PO_API', '', 1)).strip().rstrip(';').strip()
    m = re.match(r'(.*?)\b(po_\w+)\s*\((.*)\)\s*$', decl)
    if not m:
        return None
    ret, name, params = m.group(1).strip(), m.group(2), m.group(3).strip()
    args = [] if params in ('', 'void') else [parse_param(p) for p in split_params(params)]
    return ret, name, args


def parse_param(p):
    fm = re.match(r'.*\(\s*\*\s*(\w+)\s*\)\s*\(.*\)$', p)
    if fm:
        return {'name': fm.group(1), 'base': 'funptr', 'ptr': 0, 'const': False,
                'dim': None, 'c': p}
    m = re.match(r'(.*?)(\w+)\s*(\[\s*(\w*)\s*\])?$', p)
    typ, name, dim = m.group(1), m.group(2), m.group(4) if m.group(3) else None
    ptr = typ.count('*') + (1 if m.group(3) else 0)
    const = bool(re.match(r'\s*const\b', typ))
    base = re.sub(r'\bconst\b|\*|\bstruct\b', ' ', typ)
    base = re.sub(r'\s+', ' ', base).strip()
    return {'name': name, 'base': base, 'ptr': ptr, 'const': const, 'dim': dim or None,
            'c': p, 'struct': 'struct' in typ}


def doc_text(doc):
    """comment body without the comment markers, one string per line"""
    out = []
    for ln in doc.split('\n'):
        ln = re.sub(r'^\s*/\*\*?\s?', '', ln)
        ln = re.sub(r'\*/\s*$', '', ln)
        ln = re.sub(r'^\s*\* ?', '', ln)
        out.append(ln.rstrip())
    while out and not out[0].strip():
        out.pop(0)
    while out and not out[-1].strip():
        out.pop()
    return out


def shape_of(name, doc):
    """(rows, cols) as the doc states them next to the argument name, e.g. 'x  n×3'."""
    for m in re.finditer(r'(?<![\w\[])' + re.escape(name) + r'(?![\w\]])', doc):
        tail = doc[m.end():m.end() + 60]
        tail = re.split(r'[.;]\s|\n\s*\n', tail)[0]
        dm = re.search(r'(?<![\w×])(\w+)\s*×\s*(\w+)', tail)
        if dm and re.match(r'^[\s,:(]*(?:(?:\w+,\s*)*\w+\s+)?(?:out:\s*|\(?)?(?:the\s+)?'
                           r'(?:\w+\s+)?\w+\s*×', tail):
            return dm.group(1), dm.group(2)
    return None


def optional_names(doc_lines):
    names = set()
    for ln in doc_lines:
        s = re.sub(r'PO_\w+ \([^)]*\)', '', ln)
        lead = re.match(r'\s*([A-Za-z_]\w*)\s+optional\b', s)
        if lead:
            names.add(lead.group(1))
        if 'NULL' not in s:
            continue
        lead = re.match(r'\s*([A-Za-z_]\w*(?:,\s*[A-Za-z_]\w*)*)\s{2,}|\s*([A-Za-z_]\w*)\s+(?:out|in):',
                        s)
        if lead:
            names.update(n.strip() for n in (lead.group(1) or lead.group(2)).split(','))
        for m in re.finditer(r'((?:[A-Za-z_]\w*,\s*)*[A-Za-z_]\w*)\s*(?:\(|,)?\s*(?:may (?:each |also |both )?be|can be|or) NULL', s):
            names.update(n.strip() for n in m.group(1).split(','))
        for m in re.finditer(r'\b([A-Za-z_]\w*)\s*\((?:out[,:]?\s*)?(?:optional|may be NULL)', s):
            names.add(m.group(1))
    return names


def fortran_name(c, used):
    f = c
    while f.lower() in used:
        f += '_'
    used.add(f.lower())
    return f


def wrap(head, items, tail, indent):
    """Fortran free-form with & continuation, lines ≤ 100 characters."""
    out, line = [], head
    for k, it in enumerate(items):
        piece = it + (', ' if k + 1 < len(items) else '')
        if len(line) + len(piece) > 96:
            out.append(line.rstrip() + ' &')
            line = indent + '    '
        line += piece
    if len(line) + len(tail) > 96:
        out.append(line.rstrip() + ' &')
        line = indent + '    '
    out.append(line + tail)
    return out


def comment(lines, indent):
    out = []
    for ln in lines:
        ln = ln.replace('\t', ' ')
        out.append((indent + '! ' + ln).rstrip())
    return out


def interface(ret, name, args, doc, enums, structs):
    dl = doc_text(doc)
    flat = '\n'.join(dl)
    opt = optional_names(dl)
    ind = '    '
    used = {name.lower(), 'res'}
    decls, notes, fargs = [], [], []
    for a in args:
        fn = fortran_name(a['name'], used)
        fargs.append(fn)
        base, ptr = a['base'], a['ptr']
        if base == 'funptr':
            decls.append('type(c_funptr), value :: %s' % fn)
            continue
        if base in enums and ptr == 0:
            base = 'int'
        if base == 'void' and ptr == 1 or (ptr == 1 and base not in SCALAR) or (
                ptr == 1 and (a.get('struct') or base in structs)):
            decls.append('type(c_ptr), value :: %s' % fn)
            notes.append('%s: pointer to %s (c_loc of a matching bind(C) object, or c_null_ptr)'
                         % (fn, base))
            continue
        if ptr >= 2:
            decls.append('type(c_ptr)%s :: %s' % ('' if a['const'] else ', intent(inout)', fn))
            notes.append('%s: %s (address of a C pointer)' % (fn, a['c']))
            continue
        if base not in SCALAR:
            return None, 'argument %s of type %s' % (a['name'], a['c'])
        ftype = SCALAR[base]
        if ptr == 0:
            decls.append('%s, value :: %s' % (ftype, fn))
            continue
        attrs = ', intent(in)' if a['const'] else ', intent(inout)'
        if a['name'] in opt:
            attrs += ', optional'
        if base == 'char':
            decls.append('%s%s :: %s(*)' % (ftype, attrs, fn))
            notes.append('%s: NUL-terminated C string (Fortran: trim(s)//c_null_char)' % fn
                         if a['const'] else '%s: character buffer' % fn)
            continue
        shape = shape_of(a['name'], flat)
        dim = a['dim']
        if shape:
            r, c = shape
            if dim and dim.isdigit() and r.isdigit() and c.isdigit() and int(r) * int(c) != int(dim):
                shape = None
        if shape:
            r, c = shape
            if r.isdigit() and c.isdigit() and r != '1' and c != '1':
                decls.append('%s%s :: %s(%s, %s)' % (ftype, attrs, fn, c, r))
                notes.append('%s: C %s×%s row-major = Fortran %s(%s, %s): C entry (i, j) is %s(j, i)'
                             % (fn, r, c, fn, c, r, fn))
            elif c.isdigit() and c != '1':
                decls.append('%s%s :: %s(%s, *)' % (ftype, attrs, fn, c))
                notes.append('%s: C %s×%s row-major = Fortran %s(%s, %s): one column per row of C'
                             % (fn, r, c, fn, c, r))
            else:
                decls.append('%s%s :: %s(*)' % (ftype, attrs, fn))
                notes.append('%s: C %s×%s row-major, flat' % (fn, r, c))
        elif dim:
            decls.append('%s%s :: %s(%s)' % (ftype, attrs, fn, dim if dim.isdigit() else '*'))
            if dim.isdigit() and int(dim) >= 9:
                notes.append('%s(%s): flat, in C order (a matrix row-major: its first row first)'
                             % (fn, dim))
        elif a['const']:
            decls.append('%s%s :: %s(*)' % (ftype, attrs, fn))
        elif (name, a['name']) in ARRAYS or re.search(
                r'(?<![\w\[])' + re.escape(a['name']) + r'(\[|\s[^\n.;]{0,30}?\b(?:doubles|values|flags)\b)',
                flat):
            decls.append('%s%s :: %s(*)' % (ftype, attrs, fn))
        else:
            decls.append('%s%s :: %s' % (ftype, attrs, fn))   # a scalar output
    r = re.sub(r'\s+', ' ', ret.replace('const', '')).strip()
    if r == 'void':
        kind, rtype = 'subroutine', None
    elif '*' in r:
        kind, rtype = 'function', 'type(c_ptr)'
    elif r in enums or r in ('po_status', 'int', 'unsigned', 'unsigned int'):
        kind, rtype = 'function', 'integer(c_int)'
    elif r in SCALAR:
        kind, rtype = 'function', SCALAR[r]
    else:
        return None, 'return type ' + ret
    out = comment(dl, ind) if dl else []
    out += comment(['Fortran: ' + n for n in notes], ind)
    head = ind + '%s %s(' % (kind, name)
    tail = ') bind(C, name=\'%s\')' % name + (' result(res)' if rtype else '')
    out += wrap(head, fargs, tail, ind)
    out += wrap(ind + '  import :: ', KINDS[:12], '', ind + '  ')
    out += [ind + '  ' + d for d in decls]
    if rtype:
        out.append(ind + '  %s :: res' % rtype)
    out.append(ind + 'end %s %s' % (kind, name))
    return out, None


def main():
    incdir, outpath = sys.argv[1], sys.argv[2]
    headers = read_headers(incdir)
    enums, consts = set(), []
    structs = set()
    for _, text in headers:
        consts += constants(text, enums)
        structs.update(re.findall(r'typedef\s+struct\s+\w*\s*\{.*?\}\s*(\w+)\s*;',
                                  strip_comments(text), re.S))
        structs.update(re.findall(r'typedef\s+struct\s+\w+\s+(\w+)\s*;', strip_comments(text)))
    body, skipped, count = [], [], 0
    for hname, text in headers:
        items = []
        for doc, decl in declarations(text):
            p = parse_decl(decl)
            if not p:
                skipped.append('%s: unparsed declaration %s' % (hname, decl.strip()))
                continue
            lines, why = interface(p[0], p[1], p[2], doc, enums, structs)
            if lines is None:
                skipped.append('%s (%s): %s' % (p[1], hname, why))
                continue
            items += lines + ['']
            count += 1
        if items:
            body += ['    ! ---- include/porient/%s ----' % hname, ''] + items
    seen, cl = set(), []
    for n, v in consts:
        if n.lower() not in seen:
            seen.add(n.lower())
            cl.append('  integer(c_int), parameter :: %s = %d' % (n, v))
    out = [
        '! Fortran interface to porient, generated by tools/gen-fortran.py from the public',
        '! headers: do not edit. %d functions.' % count,
        '!',
        '! All matrices are row-major, as in C: a C r×c matrix is the Fortran array (c, r), so',
        '! that the C entry (i, j) is A(j, i); or pass a flat vector of r*c. Every interface',
        '! states this for its matrix arguments. Outputs are intent(inout): on an error the',
        '! library leaves them untouched. Optional arguments are the C ones that may be NULL.',
        '! Status codes are integer(c_int) (PO_OK = 0); po_c_string turns the const char *',
        '! of po_strerror / po_version into a Fortran string.',
        'module porient',
        '  use, intrinsic :: iso_c_binding',
        '  implicit none',
        '  private :: c_strlen',
        '',
    ] + cl + ['', '  interface', '    function c_strlen(s) bind(C, name=\'strlen\') result(n)',
              '      import :: c_ptr, c_size_t', '      type(c_ptr), value :: s',
              '      integer(c_size_t) :: n', '    end function c_strlen', ''] + body + [
        '  end interface',
        '',
    ]
    if skipped:
        out += ['  ! not bound (add a case to tools/gen-fortran.py):'] + \
               ['  !   ' + s for s in skipped] + ['']
    out += [
        'contains',
        '',
        '  ! The NUL-terminated C string at p as a Fortran string ('' for a null pointer).',
        '  function po_c_string(p) result(s)',
        '    type(c_ptr), intent(in) :: p',
        '    character(len=:), allocatable :: s',
        '    character(kind=c_char), pointer :: chars(:)',
        '    integer :: i, n',
        '    if (.not. c_associated(p)) then',
        '      s = \'\'',
        '      return',
        '    end if',
        '    n = int(c_strlen(p))',
        '    call c_f_pointer(p, chars, [n])',
        '    allocate(character(len=n) :: s)',
        '    do i = 1, n',
        '      s(i:i) = chars(i)',
        '    end do',
        '  end function po_c_string',
        '',
        'end module porient',
    ]
    text = '\n'.join(out) + '\n'
    if not os.path.exists(outpath) or open(outpath, encoding='utf-8').read() != text:
        with open(outpath, 'w', encoding='utf-8') as f:
            f.write(text)
    if skipped:
        sys.stderr.write('gen-fortran: %d declarations not bound:\n  %s\n'
                         % (len(skipped), '\n  '.join(skipped)))


if __name__ == '__main__':
    main()

"""Docstring pieces that several public functions share word for word (the options of the
built-in robust estimators, …), written once and put in place by `fill` when the module is
imported: a line ``{name}`` in a docstring stands for the piece, indented as that line.
`inspect.getdoc`, `help` and the tests of tests/python/test_typing.py see the whole text."""

from __future__ import annotations

import re
import textwrap
from typing import Any, Callable, TypeVar

F = TypeVar("F", bound=Callable[..., Any])


def fill(**pieces: str) -> Callable[[F], F]:
    """A decorator: each line ``{name}`` of the function's docstring replaced by the piece
    `name` (dedented text), indented as the line was. A name the docstring lacks is an
    error, so that a piece cannot silently go missing; without docstrings (python -OO)
    nothing is done."""
    def deco(f: F) -> F:
        doc = f.__doc__
        if doc is None:
            return f
        for name, text in pieces.items():
            pattern = re.compile(r"^( *)\{" + re.escape(name) + r"\}\n", re.M)
            if not pattern.search(doc):
                raise AssertionError(f"{f.__name__}: no line {{{name}}} in the docstring")
            body = textwrap.dedent(text).strip("\n") + "\n"
            doc = pattern.sub(lambda m: textwrap.indent(body, m.group(1)), doc)
        f.__doc__ = doc
        return f
    return deco

"""A recursive-descent parser for the task specification language (MODEL.md 7). No eval.

Grammar (``||`` binds tighter than ``:``; newlines separate definitions)::

    program    := { definition }
    definition := NAME [ "(" [ NAME { "," NAME } ] ")" ] ":=" expr
    expr       := par { ":" par }
    par        := term { "||" term }
    term       := call | "(" expr ")"
    call       := NAME [ "(" [ arg { "," arg } ] ")" [ "(" NAME { "," NAME } ")" ] ]
    arg        := NAME | LANDMARK | NUMBER

A LANDMARK is a landmark or place id written without spaces, its kind one
of ``door``, ``wall``, ``corner`` followed by ``:`` (``door:D1``,
``door:D1:front``, ``wall:W3#2``), so it never reads as a conditional
composition. ``#`` starts a comment only after whitespace or at the start
of a line. Errors are :class:`TaskSyntaxError` with the line, the column
and what was expected.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from vgnav.errors import VgnavError
from vgnav.language.syntax import Call, Definition, Landmark, Name, Number, Parallel, Sequence

__all__ = ["TaskSyntaxError", "parse_expression", "parse_definitions", "tokenize"]

class TaskSyntaxError(VgnavError):
    """A syntax error: ``line``, ``column`` (1-based) and the message say where and what was expected."""

    def __init__(self, message: str, line: int, column: int, source: str | None = None):
        self.line, self.column = line, column
        super().__init__(f"line {line}, column {column}: {message}", source)


@dataclass(frozen=True)
class Token:
    kind: str  # NAME LANDMARK NUMBER ( ) , := || : NEWLINE END
    text: str
    line: int
    column: int


_TOKEN = re.compile(r"""
    (?P<LANDMARK>(?:door|wall|corner):[A-Za-z0-9_]+(?::[A-Za-z0-9_]+)?(?:\#[0-9]+)?)
  | (?P<NUMBER>-?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?)
  | (?P<NAME>[A-Za-z_][A-Za-z0-9_]*)
  | (?P<DEFINE>:=)
  | (?P<PAR>\|\|)
  | (?P<SEQ>:)
  | (?P<LPAREN>\()
  | (?P<RPAREN>\))
  | (?P<COMMA>,)
""", re.VERBOSE)

_SHOW = {"DEFINE": "':='", "PAR": "'||'", "SEQ": "':'", "LPAREN": "'('", "RPAREN": "')'", "COMMA": "','",
         "NEWLINE": "the end of the line", "END": "the end of the text", "NAME": "a name", "NUMBER": "a number",
         "LANDMARK": "a landmark id"}


def tokenize(text: str, source: str | None = None) -> list[Token]:
    tokens: list[Token] = []
    for lineno, line in enumerate(text.splitlines() or [""], 1):
        col = 0
        while col < len(line):
            ch = line[col]
            if ch in " \t\r":
                col += 1
                continue
            if ch == "#" and (col == 0 or line[col - 1] in " \t"):
                break  # a comment to the end of the line
            m = _TOKEN.match(line, col)
            if m is None:
                raise TaskSyntaxError(f"unexpected character {ch!r}", lineno, col + 1, source)
            tokens.append(Token(m.lastgroup, m.group(), lineno, col + 1))
            col = m.end()
        tokens.append(Token("NEWLINE", "", lineno, len(line) + 1))
    last = tokens[-1] if tokens else Token("NEWLINE", "", 1, 1)
    tokens.append(Token("END", "", last.line, last.column))
    return tokens


class _Parser:
    def __init__(self, tokens: list[Token], source: str | None):
        self.tokens, self.i, self.source = tokens, 0, source
        self.depth = 0  # inside parentheses newlines are white space

    def peek(self) -> Token:
        while self.depth and self.tokens[self.i].kind == "NEWLINE":
            self.i += 1
        return self.tokens[self.i]

    def next(self) -> Token:
        t = self.peek()
        self.i += 1
        return t

    def fail(self, expected: str, t: Token | None = None):
        t = t or self.peek()
        found = _SHOW[t.kind] if t.kind in ("NEWLINE", "END") else repr(t.text)
        raise TaskSyntaxError(f"expected {expected}, found {found}", t.line, t.column, self.source)

    def expect(self, kind: str, what: str) -> Token:
        if self.peek().kind != kind:
            self.fail(what)
        return self.next()

    def skip_newlines(self):
        while self.tokens[self.i].kind == "NEWLINE":
            self.i += 1

    # expr := par { ":" par }
    def expr(self):
        parts = [self.par()]
        while self.peek().kind == "SEQ":
            self.next()
            parts.append(self.par())
        return parts[0] if len(parts) == 1 else Sequence(tuple(parts))

    def par(self):
        parts = [self.term()]
        while self.peek().kind == "PAR":
            self.next()
            parts.append(self.term())
        return parts[0] if len(parts) == 1 else Parallel(tuple(parts))

    def term(self):
        t = self.peek()
        if t.kind == "LPAREN":
            self.next()
            self.depth += 1
            e = self.expr()
            self.depth -= 1
            self.expect("RPAREN", "')' to close the '(' at line %d, column %d" % (t.line, t.column))
            return e
        if t.kind != "NAME":
            self.fail("a process name or '('")
        return self.call()

    def call(self) -> Call:
        name = self.next().text
        args: list = []
        binds: list[str] = []
        if self.peek().kind == "LPAREN":
            open_t = self.next()
            self.depth += 1
            if self.peek().kind != "RPAREN":
                args.append(self.arg())
                while self.peek().kind == "COMMA":
                    self.next()
                    args.append(self.arg())
            self.depth -= 1
            self.expect("RPAREN", f"',' or ')' after the arguments of {name} (opened at column {open_t.column})")
            if self.peek().kind == "LPAREN":  # the output binding: InitServo(door_i)(s)
                self.next()
                self.depth += 1
                binds.append(self.expect("NAME", f"a name for an output of {name}").text)
                while self.peek().kind == "COMMA":
                    self.next()
                    binds.append(self.expect("NAME", f"a name for an output of {name}").text)
                self.depth -= 1
                self.expect("RPAREN", f"',' or ')' after the outputs of {name}")
        return Call(name, tuple(args), tuple(binds))

    def arg(self):
        t = self.next()
        if t.kind == "NAME":
            return Name(t.text)
        if t.kind == "LANDMARK":
            return Landmark(t.text)
        if t.kind == "NUMBER":
            return Number(float(t.text))
        self.fail("an argument (a name, a landmark id like door:D1, or a number)", t)

    def definition(self) -> Definition:
        name = self.expect("NAME", "a definition's name").text
        params: list[str] = []
        if self.peek().kind == "LPAREN":
            self.next()
            self.depth += 1
            if self.peek().kind != "RPAREN":
                params.append(self.expect("NAME", "a parameter name").text)
                while self.peek().kind == "COMMA":
                    self.next()
                    params.append(self.expect("NAME", "a parameter name").text)
            self.depth -= 1
            self.expect("RPAREN", f"',' or ')' after the parameters of {name}")
        self.expect("DEFINE", f"':=' after {name}'s head")
        body = self.expr()
        if self.peek().kind not in ("NEWLINE", "END"):
            self.fail("'||', ':' or the end of the line")
        return Definition(name, tuple(params), body)


def parse_expression(text: str, source: str | None = None):
    """One expression (it may span lines inside parentheses)."""
    p = _Parser(tokenize(text, source), source)
    p.skip_newlines()
    e = p.expr()
    p.skip_newlines()
    if p.peek().kind != "END":
        p.fail("'||', ':' or the end of the expression")
    return e


def parse_definitions(text: str, source: str | None = None) -> list[Definition]:
    """Definitions, one per line (a definition continues on the next lines inside parentheses)."""
    p = _Parser(tokenize(text, source), source)
    out = []
    p.skip_newlines()
    while p.peek().kind != "END":
        out.append(p.definition())
        p.skip_newlines()
    names = [d.name for d in out]
    for d in out:
        if names.count(d.name) > 1:
            raise VgnavError(f"{d.name} is defined more than once", source)
    return out

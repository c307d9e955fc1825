"""The task specification language's syntax tree and its printer (MODEL.md 7, paper 3.1).

An expression is a process call, a parallel composition ``A || B`` (the
processes run together, each control tick) or a conditional composition
``A : B`` (B starts only after A succeeded). ``||`` binds tighter than
``:``, so ``A || B : C`` is ``(A || B) : C``; both are associative and are
kept n-ary. A call has arguments (names, landmark ids like ``door:D1``,
numbers) and may bind outputs for what follows: ``InitServo(door_i)(s)``.
A definition names an expression with parameters:
``RelPosition(door_i, s_d) := InitServo(door_i)(s) : Servo(s, s_d)``.

:func:`to_text` prints a tree back to text that parses to the same tree
(parentheses only where the precedence needs them).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Union

__all__ = ["Name", "Landmark", "Number", "Call", "Parallel", "Sequence", "Definition", "Expr", "Arg", "to_text"]


@dataclass(frozen=True)
class Name:
    """A name argument: a parameter (``door_i``), a bound value (``s``) or a keyword (``back``, ``right``)."""

    id: str


@dataclass(frozen=True)
class Landmark:
    """A landmark (or place) id argument, ``door:D1``, ``wall:W12``, ``corner:C3``, ``door:D1:front``."""

    id: str


@dataclass(frozen=True)
class Number:
    value: float


Arg = Union[Name, Landmark, Number]


@dataclass(frozen=True)
class Call:
    """``process(args)(binds)``: ``args`` may be empty (``ServoC``), ``binds`` the outputs it names."""

    process: str
    args: tuple[Arg, ...] = ()
    binds: tuple[str, ...] = ()


@dataclass(frozen=True)
class Parallel:
    """``A || B || ...``: all parts ticked each control period."""

    parts: tuple["Expr", ...]


@dataclass(frozen=True)
class Sequence:
    """``A : B : ...``: each part starts when the one before it succeeded."""

    parts: tuple["Expr", ...]


Expr = Union[Call, Parallel, Sequence]


@dataclass(frozen=True)
class Definition:
    """``name(params) := body``."""

    name: str
    params: tuple[str, ...]
    body: Expr


def _arg_text(a: Arg) -> str:
    if isinstance(a, Number):
        return repr(float(a.value)) if a.value != int(a.value) else str(int(a.value))
    return a.id


def to_text(node) -> str:
    """Text for an expression or a definition; it parses back to the same tree."""
    if isinstance(node, Definition):
        head = node.name + (f"({', '.join(node.params)})" if node.params else "")
        return f"{head} := {to_text(node.body)}"
    if isinstance(node, Call):
        text = node.process
        if node.args or node.binds:
            text += "(" + ", ".join(_arg_text(a) for a in node.args) + ")"
        if node.binds:
            text += "(" + ", ".join(node.binds) + ")"
        return text
    if isinstance(node, Parallel):
        return " || ".join(f"({to_text(p)})" if isinstance(p, (Sequence, Parallel)) else to_text(p) for p in node.parts)
    if isinstance(node, Sequence):
        return " : ".join(f"({to_text(p)})" if isinstance(p, Sequence) else to_text(p) for p in node.parts)
    raise TypeError(f"not a task-language node: {node!r}")

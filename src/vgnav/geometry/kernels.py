"""Plain laws compiled for the kernels (numba): the same functions the readable code calls.

A law is written once, as a plain Python function on floats and records (numpy structured scalars, whose fields
are read and written by name), and runs as it is from Python. :func:`compiled` gives the same function compiled:
its code object, with every plain vgnav function it calls by a global name replaced by that function compiled in
turn, so a compiled tick calls the compiled laws, never a copy of them. :data:`wrap_scalar` is
:func:`vgnav.geometry.angles.wrap_scalar` compiled.
"""

from __future__ import annotations

import types

from numba import njit

from vgnav.geometry import angles

__all__ = ["compiled", "wrap_scalar"]

_COMPILED: dict = {}


def _is_law(value) -> bool:
    """A plain (not yet compiled) function of a vgnav module: what :func:`compiled` compiles where it is called."""
    return isinstance(value, types.FunctionType) and (value.__module__ or "").startswith("vgnav.")


def compiled(law):
    """``law`` compiled with numba (``nopython``, cached on disk), once per law. The globals the compiled code
    sees are ``law``'s own, but for the plain vgnav functions among them, which are compiled the same way (so
    the laws a law calls are the compiled ones, to any depth). A law must name what it calls as globals
    (``from module import function``), not as a module's attribute."""
    if law in _COMPILED:
        return _COMPILED[law]
    namespace = dict(law.__globals__)
    twin = types.FunctionType(law.__code__, namespace, law.__name__, law.__defaults__, law.__closure__)
    twin.__qualname__, twin.__module__, twin.__doc__ = law.__qualname__, law.__module__, law.__doc__
    dispatcher = njit(cache=True)(twin)
    _COMPILED[law] = dispatcher  # before its callees: a law may call itself, or two laws each other
    for name in law.__code__.co_names:
        if _is_law(namespace.get(name)):
            namespace[name] = compiled(namespace[name])
    return dispatcher


wrap_scalar = compiled(angles.wrap_scalar)
""":func:`vgnav.geometry.angles.wrap_scalar`, compiled."""

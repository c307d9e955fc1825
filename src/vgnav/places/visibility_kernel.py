"""The visibility sweep's inner loop, compiled (numba): :mod:`vgnav.places.visibility`'s first crossings."""

from __future__ import annotations


import numpy as np
from numba import njit

__all__ = ["first_crossings"]


@njit(cache=True)
def first_crossings(r, ap, e, order, dist):  # pragma: no cover - compiled
    """Per ray ``r[i]`` (unit, from the observer), the edge ``ap[j] + u e[j]`` (relative to the observer) it
    crosses first: ``t = (ap x e) / (r x e) > 0`` and ``u = (ap x r) / (r x e)`` in [0, 1], ``|r x e| > 1e-15``;
    the lowest index among equal ``t``; -1 for none. The edges are tried nearest first (``order``, their
    distances from the observer ``dist`` ascending) and the search stops at the first edge farther than the
    nearest crossing found: no edge beyond it can be crossed nearer."""
    out = np.full(r.shape[0], -1, np.int64)
    for i in range(r.shape[0]):
        rx, ry = r[i, 0], r[i, 1]
        best = np.inf
        for k in range(order.shape[0]):
            if dist[k] > best:
                break
            j = order[k]
            denom = rx * e[j, 1] - ry * e[j, 0]
            if abs(denom) > 1e-15:
                t = (ap[j, 0] * e[j, 1] - ap[j, 1] * e[j, 0]) / denom
                if t > 0 and (t < best or (t == best and j < out[i])):
                    u = (ap[j, 0] * ry - ap[j, 1] * rx) / denom
                    if u >= 0 and u <= 1:
                        best, out[i] = t, j
    return out

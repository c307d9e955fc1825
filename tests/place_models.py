"""Test helpers for place models: a home with fix nodes (built once a session by conftest's ``home_model``) and
the fix nodes of a place graph."""

from pathlib import Path

HOME_WITH_FIXES = Path(__file__).parent / "data" / "maps" / "9ce9ab501a92ac343ab5f176545881c5.json"
"""Of the ten HouseExpo homes the fastest to build (0.7 s) with fix nodes: 7, of door and wall strategies."""


def fix_nodes(G):
    """The fix nodes of a place graph, sorted."""
    return sorted(n for n, d in G.nodes(data=True) if d["kind"] == "fix")

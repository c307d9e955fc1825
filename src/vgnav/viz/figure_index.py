"""The index page of ``vgnav figure all``: each picture with its caption (what the paper's figure shows, what
vgnav's shows, what differs), as a small self-contained HTML file linking the PNGs beside it."""

from __future__ import annotations

import html
import re

__all__ = ["index_html"]


def _inline(text: str) -> str:
    """``text`` escaped, with its `code` spans (backquoted) as <code>."""
    return re.sub(r"`([^`]+)`", r"<code>\1</code>", html.escape(text))


def index_html(entries, title: str = "vgnav: the paper's figures") -> str:
    """The page for ``entries``, ``(file_name, caption)`` pairs (a :class:`~vgnav.figures.Caption` each), the
    pictures linked by their relative file names."""
    e = html.escape
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{e(title)}</title>",
        "<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;line-height:1.4}"
        "figure{margin:2em 0;border-top:1px solid #ccc;padding-top:1em}img{max-width:100%;height:auto}"
        "dt{font-weight:bold;margin-top:.5em}dd{margin-left:1.5em}</style>",
        "</head><body>",
        f"<h1>{e(title)}</h1>",
        "<p>J. Kosecka, <i>Visually guided navigation</i>, Robotics and Autonomous Systems 21 (1997) 37-50: its "
        "figures made by <code>vgnav figure NAME</code>: the rendered camera's views (Figs. 3 and 5) and wall "
        "following (Fig. 4) on the paper's set-ups, the places, a run and the place graph (Figs. 6-10) on vgnav's "
        "embedded office floor plan (<code>vgnav figure all</code> writes this page).</p>",
        "<ul>" + "".join(f'<li><a href="#{e(name.rsplit(".", 1)[0])}">{e(c.title)}</a></li>' for name, c in entries)
        + "</ul>",
    ]
    for name, c in entries:
        anchor = e(name.rsplit(".", 1)[0])
        parts += [
            f'<figure id="{anchor}">',
            f'<a href="{e(name)}"><img src="{e(name)}" alt="{e(c.title)}"></a>',
            f"<figcaption><h2>{e(c.title)}</h2><dl>",
            f"<dt>The paper's figure</dt><dd>{_inline(c.paper)}</dd>",
            f"<dt>vgnav's</dt><dd>{_inline(c.vgnav)}</dd>",
            f"<dt>What differs</dt><dd>{_inline(c.differs)}</dd>",
            "</dl></figcaption></figure>",
        ]
    parts.append("</body></html>")
    return "\n".join(parts) + "\n"

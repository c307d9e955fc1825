"""``vgnav figure``: the paper's figures (3-10) drawn as the paper lays them out (:class:`~vgnav.figures.PaperFigures`):
the rendered camera's views (3, 5), wall following (4), the default office's places, run and place graph (6-10);
with ``all`` an index page with their captions."""

from __future__ import annotations

from vgnav.cli.common import output_folder
from vgnav.cli.place_setup import build_progress

__all__ = ["add_parser", "run"]


def add_parser(subparsers, parents) -> None:
    """``parents`` unused: the figures are the packaged robot's."""
    from vgnav.figures import FIGURE_NAMES

    p = subparsers.add_parser("figure", help="the paper's figures (3-10) on the default office, each as the paper "
                                             "lays it out",
                              description="Draw one of the paper's figures into DIR/NAME.png (fig3: the rendered "
                                          "camera's initial and desired view of the wall/floor line; fig4: wall "
                                          "following from four headings; fig5: the initial and desired view of a "
                                          "doorway; on the embedded office, fig6: a doorway's places; fig7: a "
                                          "corner's; fig8: a run, door then wall to a corner; fig9: the gateways; "
                                          "fig10: the place graph); 'all' draws them all and writes DIR/index.html "
                                          "with their captions.")
    p.add_argument("name", metavar="NAME", choices=[*FIGURE_NAMES, "all"],
                   help=f"{', '.join(FIGURE_NAMES)} or all")
    p.add_argument("--out", default="vgnav-figures", metavar="DIR",
                   help="where to write (default ./vgnav-figures, made if missing)")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar on stderr while the places build")
    p.set_defaults(func=run)


def run(args) -> int:
    """Draw the figure NAME (or all of them) into ``--out``; print each file and its title."""
    from vgnav.figures import FIGURE_NAMES, PaperFigures
    from vgnav.io import atomic_output

    out = output_folder(args.out, "--out")
    names = list(FIGURE_NAMES) if args.name == "all" else [args.name]
    out.mkdir(exist_ok=True)
    with build_progress("default office", args.quiet) as progress:
        figures = PaperFigures(progress=progress)
        entries = []
        for name in names:
            target = out / f"{name}.png"
            with atomic_output(target, "--out") as tmp:
                caption = figures.draw(name, tmp)
            entries.append((target.name, caption))
            print(f"{name}: {target}  ({caption.title})")
    if args.name == "all":
        from vgnav.viz.figure_index import index_html

        with atomic_output(out / "index.html", "--out") as tmp:
            tmp.write_text(index_html(entries), encoding="utf-8")
        print(f"index: {out / 'index.html'}")
    return 0

"""What the commands that build places share: the places' robot, a progress bar while the places build,
the place model, the navigation set-up of MAP and ``--graph``."""

from __future__ import annotations

import contextlib
import logging
import sys

from vgnav.cli.common import load_graph, load_map, load_robot

__all__ = ["place_robot", "build_progress", "place_model", "navigation_for", "recorded_map_line"]

log = logging.getLogger("vgnav")


def place_robot(args):
    """The robot of a command that builds places: the robot file, with what the place flags give in its
    stead (:func:`~vgnav.places.build.place_robot`), one configuration for the whole command."""
    from vgnav.places.build import place_robot as with_place_flags

    return with_place_flags(load_robot(args), args.fov_deg, args.min_visual_angle_deg, args.max_visual_angle_deg,
                            args.range_m)


@contextlib.contextmanager
def build_progress(name: str, quiet: bool = False):
    """A progress bar on stderr while the places of ``name`` build (none when ``quiet`` or off a terminal):
    yields the ``progress(done, total, what)`` callback, or None."""
    log.info("building places for %s", name)
    if quiet or not sys.stderr.isatty():
        yield None
        return
    from tqdm import tqdm

    with tqdm(desc=f"places of {name}", unit="landmark", file=sys.stderr, leave=False) as bar:
        def progress(done, total, what):
            bar.total = total
            bar.set_postfix_str(what, refresh=False)
            bar.update(done - bar.n)
        yield progress


def place_model(args, cfg=None, plan=None):
    """The place model of MAP (or of ``plan``, already loaded) for ``cfg`` (default: :func:`place_robot`)."""
    from vgnav.places.build import build_place_model

    cfg = cfg if cfg is not None else place_robot(args)
    plan = plan if plan is not None else load_map(args)
    with build_progress(plan.name, args.quiet) as progress:
        return build_place_model(plan, cfg, progress)


def navigation_for(args, cfg, **world):
    """The navigation set-up (:func:`~vgnav.sim.setup.navigation_setup`) of the command's MAP and --graph,
    ``world`` its keywords (blocked doors, noise, seed)."""
    from vgnav.sim.setup import navigation_setup

    graph = getattr(args, "graph", None)
    plan = load_map(args) if args.map is not None or graph is None else None
    if graph is not None:
        return navigation_setup(plan, cfg, graph=load_graph(args), graph_source=graph, **world)
    with build_progress(plan.name, args.quiet) as progress:
        return navigation_setup(plan, cfg, build_progress=progress, **world)


def recorded_map_line(nav) -> str | None:
    """``# floor plan 'NAME' recorded in the place graph FILE`` when no MAP was given."""
    if nav.graph_source is None or nav.plan.source is None or not nav.plan.source.startswith(nav.graph_source):
        return None
    return f"# floor plan {nav.plan.name!r} (sha256 {nav.plan.digest[:12]}), recorded in the place graph {nav.graph_source}"

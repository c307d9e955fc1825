"""``vgnav places``: the landmarks, places, gateways and place graph of a map (MODEL.md 6), as a summary,
as JSON (:func:`~vgnav.io.place_model_file.place_model_to_mapping`), as pictures and as a saved graph."""

from __future__ import annotations

from vgnav.cli.common import load_map, output_path, plot_path, print_json
from vgnav.cli.flags import add_place_flags, add_sensor_flags
from vgnav.cli.place_setup import place_model, place_robot
from vgnav.errors import ArgumentError

__all__ = ["add_parser", "run"]


def add_parser(subparsers, parents) -> None:
    p = subparsers.add_parser("places", parents=parents,
                              help="landmarks, places, gateways and the place graph of a map",
                              description="Extract landmarks and build the places (MODEL.md 6) of a floor plan.")
    add_place_flags(p)
    add_sensor_flags(p, frames=False)
    p.add_argument("--json", action="store_true")
    p.add_argument("--plot", metavar="FILE", help="draw every place (or, with --landmark or --gateways, what they "
                                                  "choose) over the floor (.png, .pdf or .svg)")
    shown = p.add_mutually_exclusive_group()
    shown.add_argument("--landmark", metavar="ID", help="with --plot: one landmark's places alone (door:D1 as the "
                       "paper's Fig. 6, wall:W12, corner:C3 as Fig. 7; the bare D1 too)")
    shown.add_argument("--gateways", action="store_true", help="with --plot: the gateways, labelled G1... in the "
                       "order --json lists them, over the places drawn faintly (the paper's Fig. 9)")
    p.add_argument("--save", metavar="FILE", help="write the place graph: GraphML when FILE ends in .graphml, node-link JSON otherwise")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar on stderr while the places build")
    p.set_defaults(func=run)


def run(args) -> int:
    """Build the place model of MAP; save its graph, draw it, print it."""
    from vgnav.io.place_model_file import place_model_to_mapping

    plot = plot_path(args.plot)
    save = output_path(args.save, "--save")
    picture = "--landmark" if args.landmark is not None else "--gateways" if args.gateways else None
    if picture and plot is None:
        raise ArgumentError("needs --plot FILE (it chooses what the picture shows)", picture)
    cfg = place_robot(args)
    plan = load_map(args)
    landmark = _picked_landmark(args, cfg, plan)
    model = place_model(args, cfg, plan)
    record = place_model_to_mapping(model) if args.json else None  # before a file is written: a failure leaves none
    if save is not None:
        from vgnav.io.place_graph_file import save_place_graph

        save_place_graph(model.graph, save, "--save")
    if plot is not None:
        _plot(model, landmark, args.gateways, plot)
    if args.json:
        print_json(record)
    else:
        _print_summary(model, landmark, args.gateways, plot, save)
    return 0


def _picked_landmark(args, cfg, plan) -> str | None:
    """``--landmark ID`` as a landmark id of ``plan`` (checked before its places build), or None."""
    if args.landmark is None:
        return None
    from vgnav.floorplan.landmarks import ExtractionParams, extract_landmarks
    from vgnav.places.landmark_places import resolve_landmark

    return resolve_landmark(extract_landmarks(plan, ExtractionParams.for_robot(cfg)), args.landmark, plan.name)


def _plot(model, landmark: str | None, gateways: bool, plot) -> None:
    """One landmark's places, the gateways, or every place, over the floor."""
    from vgnav.io import atomic_output

    with atomic_output(plot, "--plot") as tmp:
        if landmark is not None:
            from vgnav.viz.landmark_plots import plot_landmark

            plot_landmark(model, landmark, tmp)
        elif gateways:
            from vgnav.viz.landmark_plots import plot_gateways

            plot_gateways(model, tmp)
        else:
            from vgnav.viz.place_plots import plot_places

            plot_places(model, tmp)


def _print_summary(model, landmark: str | None, gateways: bool, plot, save) -> None:
    lm = model.landmarks
    shrunk = model.graph.graph["drive_region"].area  # free space shrunk by the robot's clearance
    print(f"{model.plan.name}: {len(lm.doorways)} doorways, {len(lm.walls)} walls, {len(lm.corners)} corners; "
          f"{len(model.places)} places, {len(model.gateways)} gateways")
    print(f"  free area {model.free_area_m2:.2f} m2; uncovered {model.uncovered_area_m2:.3f} m2 "
          f"({100 * model.uncovered_area_m2 / max(shrunk, 1e-9):.2f} % of free space shrunk by the robot's clearance, {model.clearance_m:g} m)")
    if landmark is not None:
        from vgnav.places.landmark_places import landmark_places

        own = landmark_places(model, landmark)
        print(f"  {landmark}: " + (", ".join(f"{p.id} ({p.polygon.area:.2f} m2)" for p in own) or "no places"))
    if gateways:
        from vgnav.viz.landmark_plots import gateway_labels

        labels = gateway_labels(model.gateways)
        for g in model.gateways:
            print(f"  {labels[g.id]:>5s}  {g.id} ({g.polygon.area:.2f} m2)")
    for path, what in ((plot, "picture"), (save, "place graph")):
        if path is not None:
            print(f"  {what}: {path}")

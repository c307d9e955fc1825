"""``vgnav graph``: the place graph of a map, built or loaded, drawn (the paper's Fig. 10), exported and
summarised."""

from __future__ import annotations

from vgnav.cli.common import load_graph, load_map, output_path, plot_path, print_json
from vgnav.cli.flags import add_place_flags, add_sensor_flags
from vgnav.cli.place_setup import place_model, place_robot

__all__ = ["add_parser", "run"]


def add_parser(subparsers, parents) -> None:
    p = subparsers.add_parser("graph", parents=parents,
                              help="the place graph: draw it (paper Fig. 10), export it",
                              description="Build (or load with --graph) the place graph of a map; draw it, export it, "
                                          "summarise it.")
    add_place_flags(p, map_optional=True)
    add_sensor_flags(p, frames=False)
    p.add_argument("--graph", metavar="FILE", help="a place graph saved by 'vgnav places --save' (JSON or GraphML)")
    p.add_argument("--plot", metavar="FILE", help="draw the place graph over the floor (.png, .pdf or .svg)")
    p.add_argument("--save", metavar="FILE", help="write the graph: GraphML when FILE ends in .graphml, node-link JSON otherwise")
    p.add_argument("--json", action="store_true", help="print the nodes and strategy edges as JSON")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar on stderr while the places build")
    p.set_defaults(func=run)


def run(args) -> int:
    """Build (or load) the graph; save it, draw it, print its nodes and strategy edges."""
    from vgnav.io.place_graph_file import save_place_graph

    plot = plot_path(args.plot)
    output_path(args.save, "--save")
    G, plan = _graph(args)
    if args.save:
        save_place_graph(G, args.save, "--save")
    if plot is not None:
        from vgnav.io import atomic_output
        from vgnav.viz.place_plots import plot_place_graph

        with atomic_output(plot, "--plot") as tmp:
            plot_place_graph(G, tmp, plan)
    strategy = [(u, v, d) for u, v, d in G.edges(data=True) if d.get("strategy")]
    if args.json:
        print_json(_graph_record(G, strategy))
    else:
        kinds = [d["kind"] for _, d in G.nodes(data=True)]
        print(f"{plan.name}: {kinds.count('place')} places, {kinds.count('gateway')} gateways, "
              f"{len(strategy)} strategy edges ({sum(d['strategy'] == 'door' for *_, d in strategy)} door servoing, "
              f"{sum(d['strategy'] == 'wall' for *_, d in strategy)} wall following)")
        for path, what in ((plot, "picture"), (args.save, "graph")):
            if path is not None:
                print(f"  {what}: {path}")
    return 0


def _graph(args):
    """``(graph, floor plan)``: loaded with ``--graph`` (checked against the robot and MAP), else built."""
    from vgnav.io.place_graph_file import check_graph_robot, graph_floor_plan

    if args.graph:
        G = load_graph(args)
        check_graph_robot(G, place_robot(args), args.graph)
        return G, graph_floor_plan(G, None if args.map is None else load_map(args), args.graph, args.map)
    model = place_model(args)
    return model.graph, model.plan


def _graph_record(G, strategy) -> dict:
    """The nodes (kind, landmarks, what is visible and approachable) and the strategy edges."""
    return {
        "nodes": [{"id": n, "kind": d["kind"], "landmarks": d.get("landmarks", []),
                   "visible": d.get("visible", []), "approachable": d.get("approachable", [])}
                  for n, d in G.nodes(data=True)],
        "edges": [{"from": u, "to": v, "strategy": d["strategy"], "landmark": d["landmark"], "text": d["text"],
                   "cost_m": d["cost"]} for u, v, d in strategy],
    }

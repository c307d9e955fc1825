"""The paper's figures on the embedded office, each from one call (``vgnav figure NAME``).

What each figure needs is computed here, once, by :class:`PaperFigures`
(the place model, the Fig. 4 runs, the Fig. 8 run, the plans of Figs. 9 and
10); :mod:`vgnav.viz.paper_figures` draws it, and :data:`CAPTIONS` says
for each what the paper's figure shows, what vgnav's shows and what
differs (the index page of ``vgnav figure all`` prints them).

| figure | the paper | vgnav, on the default office |
|---|---|---|
| ``fig4`` | wall following from four headings (mm) | the same headings on the Fig. 4 wall, simulated |
| ``fig6`` | a doorway's visibility region | doorway D1's two places |
| ``fig7`` | a corner's approachability region | corner C2 of room R1 |
| ``fig8`` | a door, then a wall, to a corner | a run R1 -> D1 -> W34 -> corner C24 |
| ``fig9`` | the gateways (some) | the hand-over gateways of two plans |
| ``fig10`` | the place graph (part) | those plans' places and gateways |
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["FIGURE_NAMES", "FIGURE4_STARTS", "DEMO_START", "DEMO_GOAL", "FIG6_DOOR", "FIG7_CORNER", "FIG8_START",
           "FIG8_GOAL", "Caption", "CAPTIONS", "PaperFigures"]

FIGURE_NAMES = ("fig4", "fig6", "fig7", "fig8", "fig9", "fig10")
FIGURE4_STARTS = ((-30.0, 1.0), (-120.0, 0.5), (0.0, -1.0), (-90.0, 1.0))  # (heading deg, offset m), the paper's order
DEMO_START = "3.5,2.5,0"      # room R1 of the default map, facing along the room
DEMO_GOAL = "15,2.5,90"       # room R3: through D1, along the corridor, through D3
FIG6_DOOR = "door:D1"         # between room R1 and the corridor
FIG7_CORNER = "corner:C2"     # room R1's south-west corner, between walls W2 and W3
FIG8_START = "3.5,2.5,90"     # room R1, facing doorway D1
FIG8_GOAL = "corner:C24"      # the corridor's west end: through D1, then along W34


@dataclass(frozen=True)
class Caption:
    """A figure's ``title`` and what ``paper`` (its figure), ``vgnav`` (ours) show and what ``differs``."""

    title: str
    paper: str
    vgnav: str
    differs: str


CAPTIONS = {
    "fig4": Caption(
        "Fig. 4: wall following from four initial headings",
        "Trajectories of wall following from initial headings of -30, -120, 0 and -90 deg, recorded from odometry "
        "on the robot: four panels, both axes in millimetres and scaled differently, the desired line dashed; "
        "the robot aligns with it and stops at the set position.",
        "The same four headings in simulation (`vgnav servo wall`): the default robot on a 12 m wall, "
        "1.5 m desired distance, starting {offsets} off the desired line; its path in millimetres along the wall "
        "from the start and across from the desired line, one panel per heading in the paper's order. {facts}",
        "Simulated with the geometric sensor and true poses, not odometry; the paper's start offsets are not "
        "given, these are ours; the control law has a theta term besides the paper's w = -k (rho - rho_d) "
        "(without it the lateral error shrinks by e only every several metres)."),
    "fig6": Caption(
        "Fig. 6: the places of doorway D1",
        "The visibility region of a 1 m doorway: two horopters (60 deg, the field of view, and 10 deg, for the "
        "10 m range) intersected with the two posts' visibility polygons (dark), the front half-plane only; the "
        "restricted region striped.",
        "Doorway D1 of the office ({width:.2f} m): both sides' places (hatched), each between the "
        "{alpha_min:.0f} deg and {alpha_max:.0f} deg horopters (angles labelled), where both posts are in sight "
        "(grey), within the {range:g} m range and beyond the near limit round each post ({near:.2f} m); the field "
        "of view at the near horopter, the posts and door servoing's setpoints ({setpoint:.0f} deg).",
        "Both sides, one place each (the paper draws one); places keep the robot's clearance ({clearance:g} m) off "
        "the walls and need the straight way to the setpoint clear; the near limit (a post leaving the image's "
        "top edge) is vgnav's; the door is {width:.2f} m, not 1 m; the paper ties 10 deg to its 10 m range, but "
        "the {alpha_min:.0f} deg horopter lies within {far:.1f} m of this door (5.7 m of a 1 m one), so the range "
        "does not bind."),
    "fig7": Caption(
        "Fig. 7: the approachability region of corner C2",
        "The approachability region of a corner: the visibility regions (striped) of the two walls leading to "
        "it; the camera is tilted down, so a wall is seen only from near it, within the sensor's range.",
        "Corner C2 of room R1: the places of following its walls W2 and W3 towards it (hatched: where at least "
        "1 m of the wall/floor line is seen whole, within range, and wall following has room to run to its stop "
        "point 1 m before the corner), the walls' whole bands (light), the lines followed and, from a pose of "
        "each place, the way wall following takes.",
        "vgnav's bands are computed (a piece of the line seen under at least {min_angle:.1f} deg, beyond the "
        "camera's nearest floor distance {near:.2f} m) and widen with the wall's length, so in a 6.8 x 4.8 m "
        "room they reach across it rather than hugging the wall; each wall has a place per travel direction, "
        "and only the one towards the corner is drawn."),
    "fig8": Caption(
        "Fig. 8: door servoing, then wall following to a corner",
        "Landmarks of the lab's 2-D map; the gateway between a doorway's visibility region and a wall's "
        "(checkered); starting in the doorway's region the robot servos on the door, then follows the wall, "
        "aligns with it and approaches the corner.",
        "A run on the office from room R1 (at {start}) to corner C24 at the corridor's west end: {texts}; the "
        "places the strategies ran from (hatched), the gateways they handed over in (checkered, labelled as in "
        "Fig. 9), the executed path with the camera's view cones. {facts}",
        "Simulated (geometric sensor), not recorded; vgnav's door servoing passes through the doorway, so the "
        "hand-over to the wall is in a gateway beyond it (the wall's place with another landmark's), not at "
        "the door's setpoint."),
    "fig9": Caption(
        "Fig. 9: the gateways where the plans hand over",
        "The gateway regions, which are the nodes of the place graph; some gateways omitted for clarity.",
        "The hand-over gateways of two plans on the office (Fig. 8's, R1 to corner C24, and the demo's, R1 to "
        "R3), labelled G<k> in the order `vgnav places default --json` lists the gateways, with their two places, "
        "over all places (faint).",
        "The office has {n_gateways} gateways, and they overlap (a room's every point lies in several walls' "
        "places): the other {omitted} are omitted for clarity, as in the paper; "
        "`vgnav places default --gateways --plot FILE` draws them all."),
    "fig10": Caption(
        "Fig. 10: the place graph of the two plans",
        "The place graph of the lab's landmarks: nodes are gateways (G1 ...), edges servoing strategies; G2 is "
        "the gateway between the door and the wall leading to two corners, G2 to G5 a wall following (the path "
        "of Fig. 8); some nodes and edges omitted for clarity.",
        "The place graph of Fig. 9's plans: a node per start place and hand-over gateway, named by its places "
        "(G<k> as in Fig. 9), each edge labelled with the task expression of the strategy that takes the robot "
        "from one node to the next; after the door D1 the plans branch, to a corner (Fig. 8) and along the "
        "corridor.",
        "A subgraph: the office's whole graph has {n_places} places, {n_gateways} gateways and {n_edges} "
        "strategy edges (`vgnav graph default --plot FILE` draws it); the start is a place, and a pose goal is "
        "reached by a last stretch on pose fixes, drawn dashed."),
}


class PaperFigures:
    """The office (``vgnav`` ``default``), the default robot (or ``robot``) and what the figures need, each
    computed on first use and kept for the next figure: the navigation set-up with its place model, the Fig. 4
    runs, the Fig. 8 run, the plans. ``progress(done, total, what)`` is called while the places build."""

    def __init__(self, robot=None, progress=None):
        from vgnav.io import default_robot_config

        self.robot = robot or default_robot_config()
        self._progress = progress
        self._nav = None
        self._fig8 = None
        self._plans = None

    @property
    def nav(self):
        """The navigation set-up on the office (:func:`~vgnav.navigation.navigation_setup`), built once."""
        if self._nav is None:
            from vgnav.sim.setup import navigation_setup

            self._nav = navigation_setup("default", self.robot, build_progress=self._progress)
        return self._nav

    @property
    def model(self):
        return self.nav.model

    def labels(self) -> dict[str, str]:
        from vgnav.viz.landmark_plots import gateway_labels

        return gateway_labels(self.model.gateways)

    def figure4_runs(self):
        """The four wall-following runs of Fig. 4: ``(heading_deg, offset_m, episode, scenario)``."""
        import numpy as np

        from vgnav.sim.experiments import wall_following_run
        from vgnav.sim.scenarios import wall_scenario

        cfg = self.robot
        scenario = wall_scenario(distance_m=cfg.strategies.wall_distance_m, post_height_m=cfg.camera.height_m)
        out = []
        for h, o in FIGURE4_STARTS:
            with np.errstate(all="ignore"):
                run = wall_following_run(cfg, h, o, scenario=scenario)
            out.append((h, o, run.episode, scenario, run.metrics))
        return out

    @staticmethod
    def _pose(text):
        x, y, th = (float(v) for v in text.split(","))
        return x, y, math.radians(th)

    def plans(self):
        """``{"fig8": steps, "demo": steps}``: the plans from Fig. 8's start to its corner and the demo's."""
        if self._plans is None:
            self._plans = {key: self.nav.plan_route(self._pose(s)[:2], g)[1]
                           for key, s, g in (("fig8", FIG8_START, FIG8_GOAL), ("demo", DEMO_START, DEMO_GOAL))}
        return self._plans

    def fig8_run(self):
        """The run of Fig. 8 (:meth:`~vgnav.navigation.NavigationSetup.navigate`) and its hand-overs, at the poses
        where each strategy really ended."""
        if self._fig8 is None:
            import numpy as np

            from vgnav.places.route_gateways import route_handovers

            result = self.nav.navigate(self._pose(FIG8_START), FIG8_GOAL)
            steps = self.plans()["fig8"]
            by_text = {s.text: s for s in steps}
            tr = result.trajectory
            t_end = np.cumsum([e["duration_s"] for e in result.executed]) + tr[0, 0]
            ran = [(by_text[e["text"]], t) for e, t in zip(result.executed, t_end)
                   if e["text"] in by_text and e["status"] == "succeeded"]
            poses = [tr[min(int(np.searchsorted(tr[:, 0], t - 1e-9)), len(tr) - 1), 1:3] for _, t in ran]
            self._fig8 = (result, route_handovers(self.nav.graph, [s for s, _ in ran], poses))
        return self._fig8

    def route_handovers(self):
        """The hand-overs of the two plans (Figs. 9 and 10): ``{"fig8": [...], "demo": [...]}``."""
        from vgnav.places.route_gateways import route_handovers

        return {k: route_handovers(self.nav.graph, steps) for k, steps in self.plans().items()}

    def caption(self, name: str, facts: dict | None = None) -> Caption:
        """The :data:`CAPTIONS` entry of ``name`` with its numbers filled in (from the model and ``facts``)."""
        c = CAPTIONS[name]
        values = self._caption_values(name)
        values.update(facts or {})
        return Caption(c.title, c.paper, c.vgnav.format(**values), c.differs.format(**values))

    def _caption_values(self, name: str) -> dict:
        import numpy as np

        from vgnav.places.horopter import setpoint_distance

        if name == "fig4":
            return {"offsets": ", ".join(f"{o * 1000:+.0f} mm" for _, o in FIGURE4_STARTS), "facts": ""}
        m = self.model
        if name == "fig6":
            dp = m.door_params
            door = next(d for d in m.landmarks.doorways if d.id == FIG6_DOOR).doorway
            return {"width": door.width_m, "alpha_min": math.degrees(dp.alpha_min_rad),
                    "alpha_max": math.degrees(dp.alpha_max_rad), "range": dp.range_m, "near": dp.near_m,
                    "setpoint": math.degrees(dp.setpoint_angle_rad), "clearance": m.clearance_m,
                    "far": setpoint_distance(door.width_m, dp.alpha_min_rad)}
        if name == "fig7":
            return {"min_angle": math.degrees(m.wall_params.min_angle_rad), "near": m.wall_params.near_m}
        if name == "fig8":
            return {"start": f"{FIG8_START.replace(',', ', ')} deg",
                    "texts": "", "facts": ""}
        if name == "fig9":
            shown = {h.gateway for hs in self.route_handovers().values() for h in hs if h.gateway}
            return {"n_gateways": len(m.gateways), "omitted": len(m.gateways) - len(shown)}
        G = m.graph
        kinds = [d["kind"] for _, d in G.nodes(data=True)]
        return {"n_places": kinds.count("place"), "n_gateways": kinds.count("gateway"),
                "n_edges": int(np.sum([bool(d.get("strategy")) for *_, d in G.edges(data=True)]))}

    def draw(self, name: str, path) -> Caption:
        """Draw figure ``name`` (one of :data:`FIGURE_NAMES`) to ``path``; returns its caption."""
        from vgnav.viz import paper_figures as pf

        if name == "fig4":
            runs = self.figure4_runs()
            pf.plot_figure4([r[:4] for r in runs], path, title=CAPTIONS["fig4"].title + " (simulated; mm)")
            facts = "; ".join(f"{h:g} deg: {ep.status.value}, within 2 cm / 1 deg after "
                              + ("never" if m["converged_after_m"] is None else f"{m['converged_after_m']:.1f} m")
                              for h, _, ep, _, m in runs)
            return self.caption("fig4", {"facts": f"Converged: {facts}."})
        if name == "fig6":
            pf.plot_figure6(self.model, FIG6_DOOR, path, self._title("fig6"))
            return self.caption("fig6")
        if name == "fig7":
            pf.plot_figure7(self.model, FIG7_CORNER, path, self._title("fig7"))
            return self.caption("fig7")
        if name == "fig8":
            result, handovers = self.fig8_run()
            pf.plot_figure8(self.model, self.nav.world, result, handovers, self.labels(), path, self._title("fig8"),
                            self.robot.camera.intrinsics.hfov_rad)
            texts = ", then ".join(h.text for h in handovers)
            status = f"{result.status.value}: {result.path_length_m:.1f} m in {result.time_s:.0f} s (simulated)"
            return self.caption("fig8", {"texts": texts, "facts": f"The run {status}."})
        if name == "fig9":
            shown = [h.gateway for hs in self.route_handovers().values() for h in hs if h.gateway]
            pf.plot_figure9(self.model, shown, self.labels(), path, self._title("fig9"))
            return self.caption("fig9")
        if name == "fig10":
            from vgnav.places.route_gateways import route_graph

            routes = self.route_handovers()
            R = route_graph(self.nav.graph, [routes["demo"], routes["fig8"]])
            goals = []
            last = routes["demo"][-1] if routes["demo"] else None
            if last is not None and last.gateway in R:
                goals.append((last.gateway, f"goal ({DEMO_GOAL.replace(',', ', ')} deg)"))
            pf.plot_figure10(self.nav.graph, R, self.labels(), path, self._title("fig10"), goals)
            return self.caption("fig10")
        raise ValueError(f"no figure {name!r}; the figures are {', '.join(FIGURE_NAMES)}")

    def _title(self, name: str) -> str:
        return f"{CAPTIONS[name].title} ({self.model.plan.name})"

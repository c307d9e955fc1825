"""The figures' data (:class:`PaperFigures`): what each figure needs, computed once and kept for the next, its
caption's numbers filled in from the model, and each figure drawn (:mod:`vgnav.viz.paper_figures`)."""

from __future__ import annotations

import math

from vgnav.figures.camera_views import (CameraPair, figure3_pair, figure5_pair, line_values, panels, post_values,
                                        view_values)
from vgnav.figures.captions import CAPTIONS, Caption
from vgnav.figures.setups import (DEMO_GOAL, DEMO_START, FIG3_START, FIG6_DOOR, FIG7_CORNER, FIG8_GOAL, FIG8_START,
                                  FIGURE4_STARTS, FIGURE_NAMES, pose_of)

__all__ = ["PaperFigures"]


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
        self._pairs = {}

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

    @property
    def camera_robot(self):
        """The robot with the rendered camera (:func:`~vgnav.perception.camera_models.robot_for_sensor`): the camera
        of Figs. 3 and 5, door servoing tilted down to see the posts' feet."""
        from vgnav.perception.camera_models import robot_for_sensor

        return robot_for_sensor(self.robot, "rendered")

    def figure3_pair(self) -> CameraPair:
        """Fig. 3's views (:func:`~vgnav.figures.camera_views.figure3_pair`) by :attr:`camera_robot`, made once."""
        if "fig3" not in self._pairs:
            self._pairs["fig3"] = figure3_pair(self.camera_robot)
        return self._pairs["fig3"]

    def figure5_pair(self) -> CameraPair:
        """Fig. 5's views (:func:`~vgnav.figures.camera_views.figure5_pair`) by :attr:`camera_robot`, made once."""
        if "fig5" not in self._pairs:
            self._pairs["fig5"] = figure5_pair(self.camera_robot)
        return self._pairs["fig5"]

    def plans(self):
        """``{"fig8": steps, "demo": steps}``: the plans from Fig. 8's start to its corner and the demo's."""
        if self._plans is None:
            self._plans = {key: self.nav.plan_route(pose_of(s)[:2], g)[1]
                           for key, s, g in (("fig8", FIG8_START, FIG8_GOAL), ("demo", DEMO_START, DEMO_GOAL))}
        return self._plans

    def fig8_run(self):
        """The run of Fig. 8 (:meth:`~vgnav.navigation.NavigationSetup.navigate`) and its hand-overs, at the poses
        where each strategy really ended."""
        if self._fig8 is None:
            import numpy as np

            from vgnav.places.route_gateways import route_handovers

            result = self.nav.navigate(pose_of(FIG8_START), FIG8_GOAL)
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

        if name == "fig3":
            return {**view_values(self.figure3_pair()), **line_values(self.figure3_pair()),
                    "distance": self.camera_robot.strategies.wall_distance_m, "heading": FIG3_START[0],
                    "offset": FIG3_START[1] * 1000.0}
        if name == "fig5":
            return {**view_values(self.figure5_pair()), **post_values(self.figure5_pair())}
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

        if name in ("fig3", "fig5"):
            pair = self.figure3_pair() if name == "fig3" else self.figure5_pair()
            draw = pf.plot_figure3 if name == "fig3" else pf.plot_figure5
            draw(panels(pair, line=name == "fig3"), path, f"{CAPTIONS[name].title} (the rendered camera)")
            return self.caption(name)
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

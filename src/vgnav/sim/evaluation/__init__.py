"""The navigation studies: many simulated runs, each a plain record, reduced to figures (the one home of the
studies ``benchmarks/`` prints and the suite checks).

A module per study, each run a pure function of its seeds (so runs go in any order, in any process):

- :mod:`~vgnav.sim.evaluation.rooms`: room-to-room trials on a floor plan cut at its doorways, and the sweep over
  every ordered pair of rooms (``benchmarks/navigation_sweep.py``);
- :mod:`~vgnav.sim.evaluation.pairs`, :mod:`~vgnav.sim.evaluation.real_maps`,
  :mod:`~vgnav.sim.evaluation.real_map_summary`: seeded start/goal pairs over a real map's free space, their
  trials, and their summary (``benchmarks/real_maps.py``);
- :mod:`~vgnav.sim.evaluation.handover`, :mod:`~vgnav.sim.evaluation.handover_poses`,
  :mod:`~vgnav.sim.evaluation.handover_summary`: each strategy edge of a place graph run from sampled hand-over
  poses, what the poses were like, the measured ``p_success`` (``benchmarks/handover_success.py``);
- :mod:`~vgnav.sim.evaluation.detection`: recognition in rendered images against the geometric projection on
  the same poses, and two identical doorways in view (``benchmarks/detection_accuracy.py``);
- :mod:`~vgnav.sim.evaluation.tracking`: the moving-edges tracker and line segments in its windows against the
  truth along the demo route (``benchmarks/tracking_accuracy.py``);
- :mod:`~vgnav.sim.evaluation.places`: places on real homes, what they leave uncovered and why, and each
  place against its definition (``benchmarks/houseexpo_places.py``);
- :mod:`~vgnav.sim.evaluation.ibvs`: 4-point IBVS of a free-flying camera per interaction-matrix choice, and
  the interaction matrices against finite differences (``benchmarks/ibvs_sweep.py``);
- :mod:`~vgnav.sim.evaluation.records`: what the records share (successes counted by a key, medians, counts as
  text).

The names here load on first use (PEP 562); ``summary_lines`` is the real maps' (the hand-over runs':
:func:`vgnav.sim.evaluation.handover_summary.summary_lines`).
"""

from vgnav._lazy import lazy_names

_NAMES = {
    **{name: "rooms" for name in ("TrialSetup", "trial_setup", "draw_pose", "trial_poses", "run_trial",
                                  "trial_or_error", "sweep_cells", "sweep_jobs", "sweep_head", "sweep_lines")},
    **{name: "pairs" for name in ("map_name", "PairSpace", "pair_space", "draw_pairs")},
    **{name: "real_maps" for name in ("PAIR_NOISE_PX", "SUCCESS_M", "LAST_STRETCH", "MapSetup", "map_setup",
                                      "step_lengths", "run_map_trial", "error_record", "failure_kind",
                                      "evaluate_map")},
    **{name: "real_map_summary" for name in ("summarize", "per_map", "table_lines", "summary_lines")},
    **{name: "handover" for name in ("MEASURED_STRATEGIES", "RUN_NOISE_PX", "EdgeRunSet", "HandoverSetup",
                                     "handover_setup", "edge_run_sets", "sample_poses", "chosen_edges", "run_edge",
                                     "run_error_record", "run_edge_set")},
    **{name: "handover_poses" for name in ("pose_features", "POSE_KINDS", "pose_kind_lines")},
    **{name: "handover_summary" for name in ("measured_p_success", "annotate_graph", "summarize_runs", "edge_line",
                                             "worst_edges")},
    **{name: "detection" for name in ("believed", "recognise", "Tally", "wall_frames", "door_frames",
                                      "two_doors", "two_doors_line")},
    **{name: "tracking" for name in ("tracking_setup", "end_errors", "TrackingRecord", "error_row",
                                     "tracking_lines")},
    **{name: "places" for name in ("diagnose", "evaluate", "map_lines")},
    **{name: "ibvs" for name in ("IbvsSetup", "choice_sweep", "choice_line", "fd_errors", "fd_line")},
}

__all__ = sorted(_NAMES)


__getattr__, __dir__ = lazy_names("vgnav.sim.evaluation", _NAMES, globals())

"""The regression corpus of broken, hostile and extreme inputs (issue 13), shared by the tests
(``test_hostile_inputs.py``, in process) and ``benchmarks/hostile_inputs.py`` (child processes, timed).

Each case makes its input files in a folder and returns the ``vgnav`` arguments (run from that folder)
and the output files that must not exist afterwards; ``expect`` is the exit status, ``message`` a part of
the one stderr line it must print.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import yaml

SQUARE = [[0.0, 0.0], [6.0, 0.0], [6.0, 4.0], [0.0, 4.0]]
ROOM_YAML = {"name": "room", "free_space": {"exterior": SQUARE}}
ALIAS_BOMB = ("[&a [x, x, x, x, x, x, x, x, x], "
              + ", ".join(f"&{chr(98 + k)} [{', '.join(['*' + chr(97 + k)] * 9)}]" for k in range(8)) + "]")
"""A flow sequence of nine levels of nine aliases (the 'billion laughs'): about 500 bytes that expand to\n9^9 = 387 million items, as one YAML value."""


@dataclass
class Case:
    name: str
    what: str                                     # the input class, for the table
    make: Callable[[Path], tuple[list[str], list[str]]]
    expect: int = 2
    message: str = ""                             # a part of the error line
    slow: bool = False                            # left out of the unit tests (the benchmark runs it)
    limit_s: float = 30.0                         # the benchmark's time limit for it
    tags: tuple[str, ...] = field(default=())


def _write(folder: Path, name: str, text: str | bytes) -> str:
    p = folder / name
    p.write_bytes(text) if isinstance(text, bytes) else p.write_text(text)
    return name


def _spaces(folder: Path, name: str, n_bytes: int, tail: bytes) -> str:
    """A file of ``n_bytes`` spaces then ``tail``, written 1 MB at a time (the maker stays small)."""
    with open(folder / name, "wb") as f:
        for _ in range(n_bytes >> 20):
            f.write(b" " * (1 << 20))
        f.write(tail)
    return name


def _places(name):
    return ["places", name, "-q"]


def _grid(folder: Path, yaml_fields: dict, image: bytes | None = None, image_name: str = "m.pgm") -> str:
    if image is not None:
        _write(folder, image_name, image)
    fields = {"image": image_name, "resolution": 0.05, "origin": [0.0, 0.0, 0.0], "negate": 0,
              "occupied_thresh": 0.65, "free_thresh": 0.196, **yaml_fields}
    return _write(folder, "m.yaml", yaml.safe_dump(fields))


def _pgm(w: int, h: int, pixels: bytes | None = None) -> bytes:
    return f"P5\n{w} {h}\n255\n".encode() + (pixels if pixels is not None else bytes([254]) * (w * h))


def _room_pgm(w=40, h=30) -> bytes:
    rows = []
    for r in range(h):
        rows.append(bytes([0] * w) if r in (0, h - 1) else bytes([0] + [254] * (w - 2) + [0]))
    return _pgm(w, h, b"".join(rows))


def _checkerboard(n: int) -> bytes:
    row_a = bytes([0, 254] * (n // 2))
    row_b = bytes([254, 0] * (n // 2))
    return _pgm(n, n, b"".join(row_a if r % 2 else row_b for r in range(n)))


def _zigzag(n: int) -> dict:
    """A HouseExpo home whose bottom wall is a zig-zag of ``n`` vertices (teeth 1 cm deep)."""
    xs = [10.0 * k / (n - 1) for k in range(n)]
    bottom = [[x, 0.01 * (k % 2)] for k, x in enumerate(xs)]
    return {"id": "zigzag", "verts": bottom + [[10.0, 5.0], [0.0, 5.0]]}


def _robot(folder: Path, sections: dict) -> str:
    return _write(folder, "robot.yaml", yaml.safe_dump(sections))


_OFFICE_GRAPH: list[Path] = []


def _office_graph() -> Path:
    """The default office's place graph, saved once per process by a child ``vgnav places --save`` (so a
    benchmark measuring its children's memory stays small itself)."""
    if not _OFFICE_GRAPH:
        path = Path(tempfile.mkdtemp(prefix="vgnav-hostile-")) / "office.json"
        subprocess.run([sys.executable, "-m", "vgnav.cli", "places", "default", "-q", "--save", str(path)],
                       check=True, capture_output=True)
        _OFFICE_GRAPH.append(path)
    return _OFFICE_GRAPH[0]


def _saved_graph(folder: Path, mutate=None, name="g.json") -> str:
    """The default office's place graph saved, then changed by ``mutate(data)``."""
    data = json.loads(_office_graph().read_text())
    if mutate is not None:
        mutate(data)
    return _write(folder, name, json.dumps(data))


def _first_strategy_edge(data) -> dict:
    return next(e for e in data["edges"] if e.get("strategy"))


def _drop_text(data):
    del _first_strategy_edge(data)["text"]


def _cost(value):
    def mutate(data):
        _first_strategy_edge(data)["cost"] = value
    return mutate


def _text(value):
    def mutate(data):
        _first_strategy_edge(data)["text"] = value
    return mutate


def _fifo(folder: Path) -> str:
    os.mkfifo(folder / "fifo.yaml")
    return "fifo.yaml"


def _link(folder: Path, target: str, name: str) -> str:
    os.symlink(target, folder / name)
    return name


PLAN = ["--start", "3.5,2.5,0", "--goal", "door:D1"]

CASES: list[Case] = [
    # --- maps whose parts have the wrong types -----------------------------------------------------------------
    Case("geojson_features_int", "GeoJSON `features: [1]`",
         lambda d: (_places(_write(d, "m.geojson", json.dumps({"type": "FeatureCollection", "features": [1]}))), []),
         message="features[0]: must be a GeoJSON Feature object"),
    Case("geojson_coords_dict", "GeoJSON Polygon with `coordinates: {}`",
         lambda d: (_places(_write(d, "m.geojson", json.dumps(
             {"type": "Feature", "geometry": {"type": "Polygon", "coordinates": {}}, "properties": {}}))), []),
         message="coordinates must be a list"),
    Case("yaml_doorways_int", "vgnav YAML `doorways: 5`",
         lambda d: (_places(_write(d, "m.yaml", yaml.safe_dump({**ROOM_YAML, "doorways": 5}))), []),
         message="doorways: must be a list"),
    Case("json_deep", "JSON nested 200 000 deep",
         lambda d: (_places(_write(d, "m.json", "[" * 200000 + "]" * 200000)), []),
         message="nested too deep"),
    Case("yaml_deep", "YAML nested 100 000 deep",
         lambda d: (_places(_write(d, "m.yaml", "a: " + "[" * 100000 + "]" * 100000)), []),
         message="nested too deep"),
    Case("grid_yaw_text", "map_server origin yaw not a number",
         lambda d: (_places(_grid(d, {"origin": [0.0, 0.0, "north"]}, _room_pgm())), []),
         message="origin: must be [x, y, yaw], three numbers"),
    Case("grid_bomb_header", "map_server image header 20000 x 20000 (decompression bomb)",
         lambda d: (_places(_grid(d, {}, "P5\n20000 20000\n255\n".encode() + bytes(1000))), []),
         message="400000000 cells"),
    Case("grid_resolution_tiny", "map_server `resolution: 1e-300`",
         lambda d: (_places(_grid(d, {"resolution": 1e-300}, _room_pgm())), []),
         message="resolution: must be between"),
    Case("grid_resolution_bool", "map_server `resolution: true`",
         lambda d: (_places(_grid(d, {"resolution": True}, _room_pgm())), []),
         message="resolution: must be a number"),
    Case("grid_image_outside", "map_server `image: /etc/shadow`",
         lambda d: (_places(_grid(d, {"image": "/etc/shadow"})), []),
         message="image: '/etc/shadow' lies outside the YAML's folder"),
    Case("grid_image_parent", "map_server `image: ../../x.pgm`",
         lambda d: (_places(_grid(d, {"image": "../../x.pgm"})), []),
         message="lies outside the YAML's folder"),
    Case("grid_checkerboard", "checkerboard occupancy grid 1500 x 1500",
         lambda d: (_places(_grid(d, {}, _checkerboard(1500))), []),
         message="no room for the robot"),
    Case("grid_too_many_cells", "occupancy grid of 5000 x 4000 cells over --max-cells",
         lambda d: (_places(_grid(d, {}, _pgm(5000, 4000))), []),
         message="20000000 cells, more than --max-cells"),
    # --- alias bombs, devices, FIFOs, huge geometry ---------------------------------------------------------
    Case("yaml_bomb_name", "YAML alias bomb in a map's name",
         lambda d: (_places(_write(d, "m.yaml", f"name: {ALIAS_BOMB}\nfree_space: {{exterior: {json.dumps(SQUARE)}}}\n")),
                    []),
         message="aliases"),
    Case("yaml_bomb_units", "YAML alias bomb in a map's units",
         lambda d: (_places(_write(d, "m.yaml", f"units: {ALIAS_BOMB}\nfree_space: {{exterior: {json.dumps(SQUARE)}}}\n")),
                    []),
         message="aliases"),
    Case("yaml_bomb_point", "YAML alias bomb in a point",
         lambda d: (_places(_write(d, "m.yaml", f"free_space: {{exterior: [[0, 0], [6, 0], {ALIAS_BOMB}]}}\n")), []),
         message="aliases"),
    Case("robot_bomb_radius", "YAML alias bomb in the robot's radius",
         lambda d: (["robot", "--robot", _write(d, "robot.yaml", f"base: {{radius_m: {ALIAS_BOMB}}}\n")], []),
         message="aliases"),
    Case("dev_zero", "a symlink to /dev/zero as a map",
         lambda d: (_places(_link(d, "/dev/zero", "zero.yaml")), []), message="not a regular file"),
    Case("dev_urandom", "a symlink to /dev/urandom as a map",
         lambda d: (_places(_link(d, "/dev/urandom", "random.json")), []), message="not a regular file"),
    Case("fifo", "a FIFO as a map", lambda d: (_places(_fifo(d)), []), message="not a regular file"),
    Case("robot_dev_zero", "a symlink to /dev/zero as a robot file",
         lambda d: (["robot", "--robot", _link(d, "/dev/zero", "r.yaml")], []), message="not a regular file"),
    Case("too_many_bytes", "a map of 70 MB over --max-bytes",
         lambda d: (_places(_spaces(d, "big.json", 70 << 20, b"{}")), []),
         message="more than --max-bytes"),
    Case("zigzag_100k", "a 100 000-vertex zig-zag wall",
         lambda d: (_places(_write(d, "zigzag.json", json.dumps(_zigzag(100000)))), []),
         message="100002 vertices, more than --max-vertices (5000)"),
    # --- place graph files ----------------------------------------------------------------------------------
    Case("graph_no_text", "a graph file whose edge lacks its text",
         lambda d: (["plan", *PLAN, "--graph", _saved_graph(d, _drop_text)], []), message="has no task text"),
    Case("graph_nan_cost", "a graph file with a NaN cost",
         lambda d: (["plan", *PLAN, "--graph", _saved_graph(d, _cost(float("nan")))], []),
         message="NaN is not a JSON number"),
    Case("graph_negative_cost", "a graph file with a negative cost",
         lambda d: (["plan", *PLAN, "--graph", _saved_graph(d, _cost(-3.0))], []), message="cost must be a finite"),
    Case("graph_bad_text", "a graph file with a task text that does not parse",
         lambda d: (["plan", *PLAN, "--graph", _saved_graph(d, _text("RelPosition(door:D1, ) :"))], []),
         message="task text"),
    Case("graph_other_text", "a graph file with a task text for another landmark",
         lambda d: (["plan", *PLAN, "--graph", _saved_graph(d, _text("RelPosition(door:D9, back) : Pass(door:D9)"))],
                    []),
         message="names door:D9"),
    Case("graph_other_map", "a graph built for another map",
         lambda d: (["plan", _write(d, "room.yaml", yaml.safe_dump(ROOM_YAML)), "--start", "1,1,0", "--goal", "2,2",
                     "--graph", _saved_graph(d)], []),
         message="is not the floor plan the place graph"),
    Case("graph_other_robot", "a graph built for another robot",
         lambda d: (["plan", *PLAN, "--graph", _saved_graph(d), "--robot", _robot(d, {"camera": {"max_range_m": 8.0}})],
                    []),
         message="camera.max_range_m"),
    Case("graph_other_flags", "a graph built with other place flags",
         lambda d: (["plan", *PLAN, "--graph", _saved_graph(d), "--fov-deg", "50"], []),
         message="camera.fx_px 554.256"),
    # --- arguments ------------------------------------------------------------------------------------------
    Case("noise_nan", "`run --noise-px nan`",
         lambda d: (["run", "default", *PLAN, "--noise-px", "nan", "-q"], []), message="--noise-px:"),
    Case("seed_negative", "`run --seed -1`",
         lambda d: (["run", "default", *PLAN, "--seed", "-1", "-q"], []), message="--seed:"),
    Case("odometry_nan", "`run --max-odometry-m nan`",
         lambda d: (["run", "default", *PLAN, "--max-odometry-m", "nan", "-q"], []), message="--max-odometry-m:"),
    Case("demo_out_file", "`demo --out` naming an existing file",
         lambda d: (["demo", "--out", _write(d, "taken", "x"), "-q"], []), message="--out: 'taken' is a file"),
    Case("plot_then_bad_trajectory", "`--plot p.png --trajectory /missing/t.csv`",
         lambda d: (["run", "default", *PLAN, "--plot", "p.png", "--trajectory", "/missing/t.csv", "-q"], ["p.png"]),
         message="--trajectory: folder '/missing' does not exist"),
    Case("servo_plot_folder_missing", "`servo door --plot nowhere/p.png`",
         lambda d: (["servo", "door", "--plot", "nowhere/p.png"], []), message="--plot: folder 'nowhere'"),
    # --- robot files ----------------------------------------------------------------------------------------
    Case("robot_frame_rate", "a robot file with a 1e9 Hz camera",
         lambda d: (["servo", "door", "--robot", _robot(d, {"camera": {"frame_rate_hz": 1e9}})], []),
         message="camera.frame_rate_hz: must be between"),
    Case("robot_range", "a robot file with `max_range_m: 1e300`",
         lambda d: (["robot", "--robot", _robot(d, {"camera": {"max_range_m": 1e300}})], []),
         message="camera.max_range_m: must be between"),
    Case("robot_hfov_tiny", "a robot file with `hfov_deg: 1e-9`",
         lambda d: (["robot", "--robot", _robot(d, {"camera": {"hfov_deg": 1e-9}})], []),
         message="camera.hfov_deg: must be between"),
    Case("robot_radius_5m", "a robot file with a 5 m radius",
         lambda d: (["robot", "--robot", _robot(d, {"base": {"radius_m": 5.0}})], []),
         message="base.radius_m: must be between"),
    Case("robot_too_big_for_map", "a 0.9 m robot in a map with no room for it",
         lambda d: (["plan", _write(d, "hall.yaml", yaml.safe_dump(
             {"name": "hall", "free_space": {"exterior": [[0, 0], [20, 0], [20, 1.5], [0, 1.5]]}})),
             "--start", "1,0.75,0", "--goal", "19,0.75", "--robot", _robot(d, {"base": {"radius_m": 0.9}})], []),
         message="no room for the robot"),
    Case("zigzag_5k", "a 5000-vertex zig-zag wall (at --max-vertices)", expect=0, slow=True, limit_s=600.0,
         make=lambda d: (_places(_write(d, "zigzag.json", json.dumps(_zigzag(4998)))), [])),
    # --- valid inputs that must not be refused --------------------------------------------------------------
    Case("valid_grid_4000", "a valid 4000 x 4000 occupancy grid (one room)", expect=0, slow=True,
         make=lambda d: (_places(_grid(d, {"resolution": 0.01}, _room_pgm(4000, 4000))), [])),
    Case("valid_room", "a valid small vgnav YAML room", expect=0,
         make=lambda d: (_places(_write(d, "room.yaml", yaml.safe_dump(ROOM_YAML))), [])),
]

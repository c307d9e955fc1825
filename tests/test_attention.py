"""Where the detector looks (vgnav.vision.attention): windows that cover a predicted feature's gate."""

import numpy as np
import pytest

from vgnav.vision.attention import Window, box_around, clip_segments, line_windows


@pytest.mark.parametrize("ends", [[(10.0, 200.0), (310.0, 30.0)], [(160.0, 5.0), (140.0, 235.0)],
                                  [(-40.0, 120.0), (400.0, 125.0)]])
def test_line_windows_cover_the_gate_band_and_own_it_once(ends):
    """Every point of the band (gate either side of the predicted line, ``along`` beyond its ends) that is in the
    image lies in exactly one tile's owned part and inside that tile; the tiles cover much less than the
    image for a diagonal line."""
    gate, along = 8.0, 8.0
    wins = line_windows(ends, gate, along, 320, 240)
    p = np.asarray(ends, float)
    d = (p[1] - p[0]) / np.linalg.norm(p[1] - p[0])
    n = np.array([-d[1], d[0]])
    rng = np.random.default_rng(0)
    s = rng.uniform(-along, np.linalg.norm(p[1] - p[0]) + along, 2000)
    o = rng.uniform(-gate, gate, 2000)
    q = p[0] + s[:, None] * d + o[:, None] * n
    q = q[(q[:, 0] >= 0) & (q[:, 0] < 320) & (q[:, 1] >= 0) & (q[:, 1] < 240)]
    for x in q:
        owners = [w for w in wins if w.own_lo <= x[w.axis] < w.own_hi]
        assert len(owners) == 1
        w = owners[0]
        assert w.x0 <= x[0] <= w.x1 and w.y0 <= x[1] <= w.y1
    assert sum(w.area for w in wins) < 0.45 * 320 * 240


def test_clip_segments_keeps_the_owned_part_only():
    w = Window(0, 0, 100, 50, axis=0, own_lo=20.0, own_hi=60.0)
    segs = np.array([[10.0, 10.0, 70.0, 40.0], [0.0, 5.0, 15.0, 5.0], [30.0, 0.0, 30.0, 40.0]])
    out = clip_segments(segs, w)
    np.testing.assert_allclose(out[0], [20.0, 15.0, 60.0, 35.0])
    np.testing.assert_allclose(out[1], [30.0, 0.0, 30.0, 40.0])  # across the axis: kept whole
    assert len(out) == 2


def test_box_around_ignores_points_behind_and_clips_to_the_image():
    assert box_around([[np.nan, np.nan]], 5.0, 320, 240) is None
    b = box_around([[10.0, 20.0], [np.nan, 1.0], [300.0, 250.0]], 5.0, 320, 240)
    assert (b.x0, b.y0, b.x1, b.y1) == (5, 15, 305, 240)


def test_an_unbounded_gate_looks_at_the_whole_image():
    assert line_windows([(10.0, 20.0), (200.0, 100.0)], float("inf"), float("inf"), 320, 240) == [Window(0, 0, 320, 240)]
    assert box_around([[10.0, 20.0]], float("inf"), 320, 240) == Window(0, 0, 320, 240)

"""ServoC's pan law written out (strategies.centring.centring_command) against the task function it restates."""


import numpy as np
import pytest

from vgnav.platform.kinematics import platform_jacobian
from vgnav.servo import ConstantGain, ServoTask
from vgnav.strategies.centring import centring_command
from vgnav.vision.features import MeanAbscissaFeature, PointFeature


def test_the_centring_law_written_out_is_the_servo_tasks():
    """ServoC's pan law in closed form against the task-function machinery it restates (C = 1, L at the current
    points, one input), on random points, depths, pans, tilts and fed-forward base rates: the same command."""
    rng = np.random.default_rng(0)
    for _ in range(300):
        n = int(rng.integers(1, 4))
        xy, Z = rng.normal(0, 0.4, (n, 2)), rng.uniform(0.5, 8, n)
        pan, tilt, off = rng.uniform(-1.5, 1.5), rng.uniform(0, 0.4), [rng.normal() * 0.1, rng.normal() * 0.1, 0.5]
        v, w, gain = rng.uniform(0, 0.5), rng.uniform(-1, 1), rng.uniform(0.2, 3)
        got = centring_command(xy, Z, pan, tilt, off, v, w, gain)
        current = MeanAbscissaFeature(tuple(PointFeature(float(x), float(y), float(z)) for (x, y), z in zip(xy, Z)))
        x_m = float(current.s[0])
        desired = MeanAbscissaFeature(tuple(PointFeature(float(x) - x_m, float(y), float(z))
                                            for (x, y), z in zip(xy, Z)))
        J = platform_jacobian(pan, tilt, off)
        task = ServoTask([desired], gain=ConstantGain(gain), interaction="current", jacobian=J[:, [2]],
                         input_names=("pan_rate",), combination=[[1.0]])
        want = task.command([current], feedforward_screw=J[:, :2] @ np.array([v, w]))
        assert got.u[0] == pytest.approx(want.u[0], abs=1e-12)
        assert got.CLJ[0, 0] == pytest.approx(want.CLJ[0, 0], abs=1e-12) and got.positive == want.positive
        assert got.error[0] == pytest.approx(want.error[0], abs=1e-15) and got.rank.full_rank

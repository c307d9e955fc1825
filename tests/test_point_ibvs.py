"""Point IBVS in arrays (vgnav.servo.point_ibvs): the ServoTask's law, in numpy and compiled alike."""

import numpy as np
import pytest

from vgnav import ConstantGain, ServoTask
from vgnav.geometry.se3 import rot_x, rot_z, se3_exp
from vgnav.servo.point_ibvs import HAVE_COMPILED, point_ibvs_step, point_ibvs_step_numpy, run_point_ibvs
from vgnav.sim.free_camera import point_features
from vgnav.vision.camera import CameraIntrinsics

K = CameraIntrinsics(1000, 1000, 800.0, 800.0, 500.0, 500.0)
POINTS = np.array([[-0.25, -0.25, 3.0], [-0.25, 0.25, 3.0], [0.25, 0.25, 3.0], [0.25, -0.25, 3.0]])


def pose(x, y, z, rz, rx=0.0):
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = rot_z(rz) @ rot_x(rx), (x, y, z)
    return T


DESIRED = pose(0.0, 0.0, 2.0, 0.0)


@pytest.mark.parametrize("start", [(1.0, 1.0, -3.0, 0.6, 0.0), (0.3, -0.2, 0.5, -1.2, 0.2), (0.0, 0.1, 1.5, 2.5, -0.1)])
def test_a_step_is_the_servo_tasks_current_interaction_law(start):
    _, desired = point_features(DESIRED, POINTS, K)
    s_star = np.array([f.s for f in desired])
    wTc = pose(*start)
    _, feats = point_features(wTc, POINTS, K)
    expected = wTc @ se3_exp(ServoTask(desired, ConstantGain(0.08), "current").command(feats).u * 0.5)
    mine, e = point_ibvs_step_numpy(wTc, POINTS, s_star, 0.08, 0.5)
    assert np.abs(mine - expected).max() < 1e-12
    assert e == pytest.approx(np.linalg.norm(np.array([f.s for f in feats]) - s_star))
    if HAVE_COMPILED:
        compiled, e2 = point_ibvs_step(wTc, POINTS, s_star, 0.08, 0.5)
        assert np.abs(compiled - expected).max() < 1e-12 and e2 == pytest.approx(e)


@pytest.mark.parametrize("compiled", [False, True])
def test_the_books_start_converges_to_the_pose_that_sees_the_desired_square(compiled):
    s_star = np.array([[-1, -1], [-1, 1], [1, 1], [1, -1]], float) * 0.25
    final, steps, e = run_point_ibvs(pose(1.0, 1.0, -3.0, 0.6), POINTS, s_star, 0.08, tol=1e-9, max_steps=2000,
                                     compiled=compiled)
    assert e < 1e-9 and steps < 2000
    assert np.abs(final - DESIRED).max() < 1e-6

"""The servo law's compiled linear algebra (vgnav.servo.task_kernel) against numpy's: the Jacobi SVD, the
pseudo-inverse, the positivity condition, and ServoTask's command against the law written in numpy."""

import numpy as np
import pytest

from vgnav import AdaptiveGain, ConstantGain, LineFeature, PointFeature, ServoTask, UnderconstrainedTaskError
from vgnav.servo import task_kernel
from vgnav.servo.task import positivity
from vgnav.vision.features import PointFeatures


def test_the_jacobi_svd_gives_numpys_singular_values_and_an_orthogonal_V():
    rng = np.random.default_rng(0)
    for _ in range(500):
        k, m = int(rng.integers(1, 10)), int(rng.integers(1, 7))
        A = rng.normal(size=(k, m)) * rng.uniform(0.1, 10, m)
        s, V, B = task_kernel.jacobi_svd(A)
        n = min(k, m)
        np.testing.assert_allclose(s[:n], np.linalg.svd(A, compute_uv=False), rtol=1e-13, atol=1e-14 * s[0])
        assert np.all(np.diff(s) <= 0) and np.abs(s[n:]).max(initial=0) <= 1e-13 * s[0]
        np.testing.assert_allclose(V.T @ V, np.eye(m), atol=1e-14)
        np.testing.assert_allclose(A @ V, B, atol=1e-13 * s[0])


def test_the_pseudo_inverse_is_numpys_also_without_full_rank():
    rng = np.random.default_rng(1)
    for trial in range(500):
        k, m = int(rng.integers(1, 10)), int(rng.integers(1, 7))
        A = rng.normal(size=(k, m))
        if trial % 3 == 0 and m > 1:
            A[:, -1] = 2.0 * A[:, 0]  # a lost direction
        np.testing.assert_allclose(task_kernel.pinv(A), np.linalg.pinv(A), atol=1e-12)


def _with_eigenvalues(rng, lam):
    """A real matrix with the eigenvalues ``lam`` (conjugate pairs adjacent), by a random similarity."""
    m, D, i = len(lam), np.zeros((len(lam), len(lam))), 0
    while i < m:
        if lam[i].imag != 0:
            D[i:i + 2, i:i + 2] = [[lam[i].real, lam[i].imag], [-lam[i].imag, lam[i].real]]
            i += 2
        else:
            D[i, i], i = lam[i].real, i + 1
    S = rng.normal(size=(m, m)) + 2 * np.eye(m)
    return S @ D @ np.linalg.inv(S)


def test_the_positivity_condition_is_the_sign_of_the_eigenvalues_real_parts():
    rng = np.random.default_rng(2)
    for trial in range(3000):
        m = int(rng.integers(1, 7))
        M = np.eye(m) * rng.uniform(0.01, 3) + rng.normal(0, rng.choice([0.1, 0.5, 1.0, 2.0]), (m, m))
        used = np.eye(m) + rng.normal(0, 0.1, (m, m))
        want = bool(np.all(np.linalg.eigvals(M @ np.linalg.inv(used)).real > 0))
        assert positivity(M, used) == want
    for _ in range(2000):  # an eigenvalue (or a pair) 1e-3 to 1e-6 off the imaginary axis, either side
        m = int(rng.integers(2, 7))
        lam = rng.uniform(0.2, 3, m).astype(complex)
        a = rng.choice([-1, 1]) * rng.choice([1e-3, 1e-4, 1e-5, 1e-6])
        lam[0], lam[1] = (complex(a, 0.7), complex(a, -0.7)) if rng.random() < 0.5 else (complex(a), lam[1])
        assert positivity(_with_eigenvalues(rng, lam), np.eye(m)) == (a > 0)
    assert positivity(np.array([[2.0]]), np.array([[0.5]])) and not positivity(np.array([[2.0]]), np.array([[-0.5]]))


def _numpy_law(task, current, jacobian=None, feedforward_screw=None):
    """ServoTask's default law in numpy: ``u = pinv(L J) (-lambda W (s - s_d) - L T_ff)`` and what it carries."""
    err = np.concatenate([c.error(d) for c, d in zip(current, task.desired)])
    L_s = np.vstack([c.aligned_to(d).interaction_matrix() for c, d in zip(current, task.desired)])
    L = {"desired": task.L_desired, "current": L_s, "mean": 0.5 * (L_s + task.L_desired)}[task.interaction.value]
    J = task.jacobian if jacobian is None else jacobian
    ff = np.zeros(len(err)) if feedforward_screw is None else L @ feedforward_screw
    C = np.linalg.pinv(L @ J)
    lam = task.gain(np.max(np.abs(err)))
    CLJ, CLJ_used = C @ L_s @ J, C @ L @ J
    return {"u": C @ (-lam * task.weights * err - ff), "error": err, "L": L @ J, "task_error": C @ err, "CLJ": CLJ,
            "CLJ_used": CLJ_used, "sv": np.linalg.svd(L @ J, compute_uv=False),
            "positive": bool(np.all(np.linalg.eigvals(CLJ @ np.linalg.pinv(CLJ_used)).real > 0))}


def _square(rng, n, z):
    xy = rng.uniform(-0.3, 0.3, (n, 2)) + np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]] * 2)[:n] * 0.15
    return xy, z * rng.uniform(0.8, 1.2, n)


@pytest.mark.parametrize("choice", ["desired", "current", "mean"])
def test_the_compiled_law_is_the_numpy_law_to_rounding(choice):
    """Every interaction choice, constant and adaptive gains, the camera screw or some of it, a platform-like
    Jacobian given once or per command, weights and a fed-forward screw: the same command to 1e-12."""
    rng = np.random.default_rng({"desired": 3, "current": 4, "mean": 5}[choice])
    for trial in range(300):
        n = int(rng.integers(3, 7))
        xy, Z = _square(rng, n, rng.uniform(0.8, 3))
        desired = [PointFeature(float(x), float(y), float(z)) for (x, y), z in zip(xy, Z)]
        cur = xy + rng.normal(0, 0.03, xy.shape)
        current = [PointFeature(float(x), float(y), float(z * rng.uniform(0.9, 1.1))) for (x, y), z in zip(cur, Z)]
        gain = ConstantGain(float(rng.uniform(0.1, 3))) if trial % 2 else AdaptiveGain(4.0, 0.4, 30.0)
        kw, ckw = {"gain": gain, "interaction": choice}, {}
        kind = trial % 4
        if kind == 1:
            kw["dof"] = sorted(rng.choice(6, int(rng.integers(1, 6)), replace=False).tolist())
        elif kind >= 2:
            kw["jacobian"] = np.linalg.qr(rng.normal(size=(6, 6)))[0][:, :int(rng.integers(1, 7))]
            if kind == 3:
                ckw["jacobian"] = kw["jacobian"] + rng.normal(0, 0.05, kw["jacobian"].shape)
        if trial % 5 == 0:
            kw["weights"] = rng.uniform(0.5, 2, 2 * n)
        if trial % 3 == 0:
            ckw["feedforward_screw"] = rng.normal(0, 0.1, 6)
        task = ServoTask(desired, **kw)
        got, want = task.command(current, **ckw), _numpy_law(task, current, **ckw)
        for name in ("u", "error", "L", "task_error", "CLJ", "CLJ_used"):
            np.testing.assert_allclose(getattr(got, name), want[name], rtol=1e-12, atol=1e-12, err_msg=name)
        np.testing.assert_allclose(got.rank.singular_values, want["sv"], rtol=1e-12, atol=1e-14 * want["sv"][0])
        assert got.positive == want["positive"] and got.gain == float(gain(np.max(np.abs(want["error"]))))
        assert got.rank.full_rank and got.rank.condition == pytest.approx(want["sv"][0] / want["sv"][-1], rel=1e-12)


def test_the_points_as_one_feature_command_as_the_points_one_by_one():
    rng = np.random.default_rng(6)
    for choice in ("desired", "current", "mean"):
        xy, Z = _square(rng, 4, 1.5)
        cur, cZ = xy + rng.normal(0, 0.05, xy.shape), Z * 1.1
        one = ServoTask([PointFeatures(xy, Z)], interaction=choice).command([PointFeatures(cur, cZ)])
        each = ServoTask([PointFeature(float(x), float(y), float(z)) for (x, y), z in zip(xy, Z)], interaction=choice)
        many = each.command([PointFeature(float(x), float(y), float(z)) for (x, y), z in zip(cur, cZ)])
        for name in ("u", "error", "L", "task_error", "CLJ", "CLJ_used"):
            np.testing.assert_array_equal(getattr(one, name), getattr(many, name))
        assert one.positive == many.positive and one.rank.rank == many.rank.rank


def test_a_command_that_lost_rank_names_the_motion_no_feature_sees():
    desired = [PointFeature(0.1, 0.0, 1.0), PointFeature(-0.1, 0.05, 1.0)]
    task = ServoTask(desired, dof=["vx", "wy"], interaction="current")
    with pytest.raises(UnderconstrainedTaskError, match=r"rank 1, which cannot constrain 2 .* changes no feature"):
        task.command([PointFeature(0.0, 0.0, 1.0), PointFeature(0.0, 0.0, 1.0)])  # vx and wy move x alike
    line = LineFeature(0.3, 1.2, (0.0, 0.9, 0.3, -0.5))
    assert ServoTask([line], dof=["vy", "wz"]).command([LineFeature(0.31, 1.25, line.plane)]).rank.full_rank

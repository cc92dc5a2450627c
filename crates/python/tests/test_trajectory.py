"""Trajectories against the independent pure-Python reference (reference.py)."""

import math
import random

import numpy as np
import pytest

import sslplan
from reference import sample1d, traj1d, traj2d


def cases(seed, n):
    rng = random.Random(seed)
    for _ in range(n):
        vmax, amax = rng.uniform(0.5, 4.0), rng.uniform(0.5, 5.0)
        yield (
            rng.uniform(-5, 5),
            rng.uniform(-vmax, vmax),
            rng.uniform(-5, 5),
            vmax,
            amax,
        )


@pytest.mark.parametrize("case", list(cases(1, 300)))
def test_1d_matches_closed_form(case):
    s0, v0, s1, vmax, amax = case
    traj = sslplan.Trajectory1d(s0, v0, s1, vmax, amax)
    parts, total = traj1d(s0, v0, s1, vmax, amax)
    assert traj.total_time == pytest.approx(total, rel=1e-9, abs=1e-9)
    for k in range(21):
        t = total * k / 20
        want = sample1d(parts, total, s1, t)
        got = traj.sample(t)
        assert got[0] == pytest.approx(want[0], abs=1e-7)
        assert got[1] == pytest.approx(want[1], abs=1e-7)


def test_1d_overspeed_brakes_first():
    # 2 m/s above vmax (beyond the 0.2 m/s clamp): braked at amax down to vmax first.
    traj = sslplan.Trajectory1d(0.0, 3.0, 10.0, 1.0, 2.0)
    parts, total = traj1d(0.0, 3.0, 10.0, 1.0, 2.0)
    assert traj.total_time == pytest.approx(total, rel=1e-9)
    assert traj.sample(0.1)[2] == pytest.approx(-2.0)


@pytest.mark.parametrize("seed", range(60))
def test_2d_matches_bisection_over_alpha(seed):
    rng = random.Random(seed)
    s0 = (rng.uniform(-5, 5), rng.uniform(-4, 4))
    s1 = (rng.uniform(-5, 5), rng.uniform(-4, 4))
    vmax, amax = rng.uniform(1, 4), rng.uniform(1, 5)
    v0 = (0.0, 0.0) if seed % 2 else (rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5))
    traj = sslplan.Trajectory2d(s0, v0, s1, vmax, amax)
    alpha, total, sample = traj2d(s0, v0, s1, vmax, amax)
    assert traj.total_time == pytest.approx(total, abs=1e-6)
    assert traj.alpha == pytest.approx(alpha, abs=1e-5)
    for k in range(11):
        t = total * k / 10
        want, got = sample(t), traj.sample(t)
        for i in range(2):
            assert got[i][0] == pytest.approx(want[i][0], abs=1e-4)
            assert got[i][1] == pytest.approx(want[i][1], abs=1e-4)
    assert traj.sample(total + 1.0)[0] == pytest.approx(s1, abs=1e-9)


def test_orientation_turns_the_short_way():
    traj = sslplan.TrajectoryOrientation(3.0, 0.0, -3.0, 10.0, 20.0)
    # 2 pi - 6 rad forwards through pi, from rest to rest
    parts, total = traj1d(3.0, 0.0, 2 * math.pi - 3.0, 10.0, 20.0)
    assert traj.total_time == pytest.approx(total, rel=1e-9)
    assert traj.sample(0.5 * total)[1] > 0
    assert traj.sample(total)[0] == pytest.approx(-3.0, abs=1e-12)


def ts_for(total):
    return np.concatenate([[-1.0, 0.0], np.linspace(0.0, total, 257), [total + 2.0]])


@pytest.mark.parametrize("case", list(cases(2, 20)))
def test_sample_many_equals_sample(case):
    s0, v0, s1, vmax, amax = case
    trajs = [
        sslplan.Trajectory1d(s0, v0, s1, vmax, amax),
        sslplan.TrajectoryOrientation(s0, v0, s1, vmax, amax),
        sslplan.Trajectory2d((s0, s1), (v0, 0.0), (s1, s0), vmax, amax),
    ]
    rng = np.random.default_rng(len(str(case)))
    for traj in trajs:
        sorted_ts = ts_for(traj.total_time)
        # Sorted times walk the phases; shuffled ones find each sample's phase on its own.
        for ts in (sorted_ts, rng.permutation(sorted_ts)):
            many = traj.sample_many(ts)
            for k, t in enumerate(ts):
                one = traj.sample(float(t))
                for i in range(3):
                    assert np.array_equal(many[i][k], np.asarray(one[i]))


def test_sample_many_shapes_and_inputs():
    t2 = sslplan.Trajectory2d((0, 0), (0, 0), (1, 2), 2, 3)
    pos, vel, acc = t2.sample_many(np.linspace(0, 1, 7))
    assert pos.shape == vel.shape == acc.shape == (7, 2)
    assert pos.dtype == np.float64
    # lists, integer arrays and strided views are accepted
    assert t2.sample_many([0, 1])[0].shape == (2, 2)
    assert np.array_equal(t2.sample_many(np.arange(3))[0], t2.sample_many([0.0, 1.0, 2.0])[0])
    strided = np.linspace(0, 1, 20)[::3]
    assert np.array_equal(t2.sample_many(strided)[0], t2.sample_many(strided.copy())[0])
    assert t2.sample_many(np.empty(0))[0].shape == (0, 2)
    t1 = sslplan.Trajectory1d(0, 0, 1, 2, 3)
    assert t1.sample_many(np.zeros(5))[0].shape == (5,)

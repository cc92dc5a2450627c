"""Independent pure-Python trajectories the tests check the package against: the 1D
time-optimal bang-bang profile in closed form and the 2D synchronization by bisection over
the angle alpha that splits the limits between the axes."""

import math


def traj1d(s0, v0, s1, vmax, amax):
    """Parts ``[(t_start, s, v, a)]`` and the total time of the time-optimal profile from
    ``(s0, v0)`` to rest at ``s1`` (no overspeed clamping)."""
    stop = s0 + v0 * abs(v0) / (2 * amax)
    if stop == s1:
        t = abs(v0) / amax
        return [(0.0, s0, v0, -math.copysign(amax, v0) if v0 else 0.0)], t
    sign = 1.0 if s1 > stop else -1.0
    dist, u = (s1 - s0) * sign, v0 * sign
    # peak speed w: from u to w at +-amax, then w to 0 at -amax, covering dist
    w = min(vmax, math.sqrt(max(0.0, (2 * amax * dist + u * u) / 2)))
    a1 = amax if w >= u else -amax
    d1 = (w * w - u * u) / (2 * a1)
    d3 = w * w / (2 * amax)
    cruise = max(0.0, dist - d1 - d3)
    t1, t2, t3 = (w - u) / a1, cruise / w if w > 0 else 0.0, w / amax
    parts = [
        (0.0, s0, v0, a1 * sign),
        (t1, s0 + d1 * sign, w * sign, 0.0),
        (t1 + t2, s0 + (d1 + cruise) * sign, w * sign, -amax * sign),
    ]
    return parts, t1 + t2 + t3


def sample1d(parts, total, s1, t):
    """``(pos, vel, acc)`` of a profile from ``traj1d`` at time ``t``."""
    if t >= total:
        return s1, 0.0, 0.0
    t = max(t, 0.0)
    t0, s, v, a = [p for p in parts if p[0] <= t][-1]
    dt = t - t0
    return s + v * dt + 0.5 * a * dt * dt, v + a * dt, a


def sync_alpha(s0, v0, s1, vmax, amax, steps=100):
    """Bisection over alpha in [0, pi/2] for equal arrival times of both axes, with the x axis
    given cos(alpha) of the limits and the y axis sin(alpha)."""

    def gap(alpha):
        c, s = math.cos(alpha), math.sin(alpha)
        tx = traj1d(s0[0], v0[0], s1[0], vmax * c, amax * c)[1]
        ty = traj1d(s0[1], v0[1], s1[1], vmax * s, amax * s)[1]
        return tx - ty

    lo, hi = 1e-9, math.pi / 2 - 1e-9
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        if gap(mid) < 0:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def traj2d(s0, v0, s1, vmax, amax):
    """``(alpha, total_time, sample)`` of the synchronized 2D profile; ``sample(t)`` gives
    ``(pos, vel, acc)`` as ``(x, y)`` tuples."""
    alpha = sync_alpha(s0, v0, s1, vmax, amax)
    c, s = math.cos(alpha), math.sin(alpha)
    px, tx = traj1d(s0[0], v0[0], s1[0], vmax * c, amax * c)
    py, ty = traj1d(s0[1], v0[1], s1[1], vmax * s, amax * s)

    def sample(t):
        x = sample1d(px, tx, s1[0], t)
        y = sample1d(py, ty, s1[1], t)
        return tuple((x[i], y[i]) for i in range(3))

    return alpha, max(tx, ty), sample

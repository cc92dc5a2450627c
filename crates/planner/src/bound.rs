//! Cheap lower bounds on trajectory times, used to skip candidates whose total time alone
//! already exceeds the best penalty (exact pruning: they could never be chosen).

use glam::DVec2;

/// Time (s) of the 1D time-optimal bang-bang trajectory from `s0` (m) with velocity `v0`
/// (m/s) to rest at `s1` (m) under `vmax` (m/s) and `amax` (m/s^2), both > 0: braking to
/// `vmax` first when faster, then accelerate / cruise / decelerate, in closed form.
#[inline]
pub(crate) fn time_1d(s0: f64, v0: f64, s1: f64, vmax: f64, amax: f64) -> f64 {
    let mut t = 0.0;
    let mut s = s0;
    let mut v = v0;
    if v.abs() > vmax {
        let dt = (v.abs() - vmax) / amax;
        let a = -amax.copysign(v);
        s += v * dt + 0.5 * a * dt * dt;
        v = vmax.copysign(v);
        t += dt;
    }
    let mut d = s1 - s;
    if d < 0.0 {
        d = -d;
        v = -v;
    }
    // Moving away: brake to rest, which puts the target further ahead.
    if v < 0.0 {
        t += -v / amax;
        d += v * v / (2.0 * amax);
        v = 0.0;
    }
    // Too fast to stop in time: brake to rest beyond, then come back from rest.
    let d_stop = v * v / (2.0 * amax);
    if d_stop > d {
        t += v / amax;
        d = d_stop - d;
        v = 0.0;
    }
    // Accelerate to the peak speed vp, then decelerate: (vp^2 - v^2)/2a + vp^2/2a = d.
    let vp2 = amax * d + 0.5 * v * v;
    if vp2 <= vmax * vmax {
        let vp = vp2.sqrt();
        t + (vp - v) / amax + vp / amax
    } else {
        let d_ramps = (2.0 * vmax * vmax - v * v) / (2.0 * amax);
        t + (vmax - v) / amax + vmax / amax + (d - d_ramps) / vmax
    }
}

/// A lower bound (s) on the total time of the synchronized 2D trajectory from `s0` with
/// velocity `v0` to rest at `s1` under `vmax`, `amax`, for `|v0| <= vmax`.
///
/// Physical, so it holds whatever split of the limits the generator picks: each axis moves
/// with `|a| <= amax` and, as `|v0| <= vmax`, `|v| <= vmax`, so it is no faster than the
/// 1D optimum on the full limits; and the 2D motion has `|a| <= amax` and
/// `|v| <= sqrt(vmax^2 + |v0|^2)`, so its projection on the line to the target is no faster
/// than the 1D optimum there with these limits.
#[inline]
pub(crate) fn lower_bound_2d(s0: DVec2, v0: DVec2, s1: DVec2, vmax: f64, amax: f64) -> f64 {
    let tx = time_1d(s0.x, v0.x, s1.x, vmax, amax);
    let ty = time_1d(s0.y, v0.y, s1.y, vmax, amax);
    let mut t = tx.max(ty);
    let d = s1 - s0;
    let len = d.length();
    if len > 1e-9 {
        let u = d / len;
        let vb = (vmax * vmax + v0.length_squared()).sqrt();
        t = t.max(time_1d(0.0, v0.dot(u), len, vb, amax));
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use sslplan_trajectory::{Limits, Traj1d, Traj2d};

    /// Independent 1D reference: simulate the bang-bang control law in tiny time steps.
    fn simulated_time(s0: f64, v0: f64, s1: f64, vmax: f64, amax: f64) -> f64 {
        let dt = 1e-4;
        let (mut s, mut v, mut t) = (s0, v0, 0.0);
        for _ in 0..2_000_000 {
            let d = s1 - s;
            if d.abs() < 2e-3 && v.abs() < 0.02 {
                return t;
            }
            // Brake when the stopping distance reaches the remaining distance in the
            // direction of motion, else accelerate toward the target.
            let over_speed = v.abs() > vmax;
            let must_brake = v * d > 0.0 && v * v / (2.0 * amax) >= d.abs();
            let a = if over_speed || must_brake {
                -amax.copysign(v)
            } else if v.abs() >= vmax && v * d > 0.0 {
                0.0
            } else {
                amax.copysign(d)
            };
            let vn = (v + a * dt).clamp(-vmax.max(v.abs()), vmax.max(v.abs()));
            s += 0.5 * (v + vn) * dt;
            v = vn;
            t += dt;
        }
        f64::INFINITY
    }

    proptest! {
        #[test]
        fn time_1d_matches_traj1d(s0 in -5.0..5.0f64, v0 in -4.0..4.0f64, s1 in -5.0..5.0f64,
                                  vmax in 0.5..4.0f64, amax in 0.5..5.0f64) {
            let t = Traj1d::new(s0, v0, s1, Limits::new(vmax, amax).unwrap()).unwrap();
            let v0c = if v0.abs() > vmax && v0.abs() < vmax + sslplan_trajectory::OVERSPEED_CLAMP {
                vmax.copysign(v0)
            } else { v0 };
            prop_assert!((time_1d(s0, v0c, s1, vmax, amax) - t.total_time()).abs() < 1e-9);
        }

        #[test]
        fn time_1d_matches_a_simulation(s0 in -3.0..3.0f64, v0 in -2.0..2.0f64,
                                        s1 in -3.0..3.0f64) {
            // Away from the target: near it the simulation's stopping test is ambiguous.
            prop_assume!((s1 - s0).abs() > 0.2);
            let (vmax, amax) = (2.5, 3.0);
            // Degenerate too: heading for the target with a stopping distance within 1 cm
            // of it. The closed form comes back from an overshoot of a fraction of a
            // millimetre (up to 2 sqrt(0.01 / amax) = 0.12 s), which the simulation's 2 mm
            // stopping tolerance accepts without the return (s0 = -1.2142, v0 = 1.2230,
            // s1 = -0.9656: 0.437 s against 0.401 s).
            let d_stop = v0 * v0 / (2.0 * amax);
            prop_assume!(v0 * (s1 - s0) <= 0.0 || (d_stop - (s1 - s0).abs()).abs() > 0.01);
            let sim = simulated_time(s0, v0, s1, vmax, amax);
            prop_assert!((time_1d(s0, v0, s1, vmax, amax) - sim).abs() < 0.02,
                "closed form {} simulation {}", time_1d(s0, v0, s1, vmax, amax), sim);
        }

        #[test]
        fn bound_never_exceeds_the_2d_time(x0 in -5.0..5.0f64, y0 in -5.0..5.0f64,
                                           x1 in -5.0..5.0f64, y1 in -5.0..5.0f64,
                                           sp in 0.0..1.0f64, ang in -3.2..3.2f64,
                                           vmax in 0.5..4.0f64, amax in 0.5..5.0f64) {
            let v0 = DVec2::from_angle(ang) * sp * vmax;
            let s0 = DVec2::new(x0, y0);
            let s1 = DVec2::new(x1, y1);
            let t = Traj2d::new(s0, v0, s1, Limits::new(vmax, amax).unwrap()).unwrap();
            prop_assert!(lower_bound_2d(s0, v0, s1, vmax, amax) <= t.total_time() + 1e-9);
        }
    }
}

//! A slow-down or emergency brake drives the chosen path slower (issue 11, item 6): every
//! position of the slowed trajectory lies on the original trajectory's curve, in the same
//! order, and the speed stays within the reduced limit. Checked against a dense polyline of
//! the original computed here, not against the warp's own arithmetic.

use proptest::prelude::*;
use sslplan_planner::{brake_along, slow_along};
use sslplan_trajectory::{Composed2d, DVec2, Limits, Traj2d};

/// The original sampled every 1 ms: a polyline of its curve.
fn polyline(traj: &Composed2d) -> Vec<DVec2> {
    let n = (traj.total_time() / 1e-3).ceil() as usize + 1;
    (0..=n)
        .map(|i| traj.position((i as f64 * 1e-3).min(traj.total_time())))
        .collect()
}

/// Distance (m) of `p` to segment `a`-`b` and the parameter of the closest point.
fn to_segment(p: DVec2, a: DVec2, b: DVec2) -> (f64, f64) {
    let d = b - a;
    let l2 = d.length_squared();
    let u = if l2 > 0.0 {
        ((p - a).dot(d) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    ((a + d * u - p).length(), u)
}

/// Distance (m) of `p` to the polyline from segment `from` on, and where (segment index
/// plus parameter) the closest point is.
fn on_curve(line: &[DVec2], p: DVec2, from: f64) -> (f64, f64) {
    let mut best = (f64::INFINITY, from);
    for k in (from.floor() as usize)..line.len().saturating_sub(1) {
        let (d, u) = to_segment(p, line[k], line[k + 1]);
        let at = k as f64 + u;
        if d < best.0 - 1e-12 && at >= from - 1e-9 {
            best = (d, at);
        }
    }
    best
}

fn two_part(
    s0: (f64, f64),
    v0: (f64, f64),
    idest: (f64, f64),
    dest: (f64, f64),
    t_switch: f64,
    l: Limits,
) -> Option<Composed2d> {
    let v = |p: (f64, f64)| DVec2::new(p.0, p.1);
    let first = Traj2d::new(v(s0), v(v0).clamp_length_max(l.vmax), v(idest), l).ok()?;
    Composed2d::new(first, t_switch, v(dest), l).ok()
}

/// Checks that `slow` follows `orig`'s curve in order; returns the largest deviation.
fn check_follows(orig: &Composed2d, slow: &Composed2d) -> Result<(), TestCaseError> {
    let line = polyline(orig);
    let mut from = 0.0;
    let end = slow.total_time();
    prop_assert!(end.is_finite());
    let n = 400;
    for i in 0..=n {
        let t = end * i as f64 / n as f64;
        let (d, at) = on_curve(&line, slow.position(t), from);
        // Within the polyline's chord error (3 m/s * 1 ms = 3 mm, far less off the curve).
        prop_assert!(d < 2e-3, "t {t}: {d} m off the curve");
        from = at;
    }
    // The velocity does not jump at the start.
    prop_assert!((slow.velocity(0.0) - orig.velocity(0.0)).length() < 1e-9);
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn a_slow_down_stays_on_the_path_within_the_limit(
        s0 in (-3.0..3.0, -3.0..3.0), v0 in (-3.0..3.0, -3.0..3.0),
        idest in (-3.0..3.0, -3.0..3.0), dest in (-3.0..3.0, -3.0..3.0),
        t_switch in 0.0..2.0, factor in 0.1..0.9,
    ) {
        let l = Limits::new(3.0, 3.0).unwrap();
        let Some(orig) = two_part(s0, v0, idest, dest, t_switch, l) else { return Ok(()) };
        let vmax = factor * l.vmax;
        let slow = slow_along(orig, vmax, l);
        check_follows(&orig, &slow)?;
        // It ends where the original ends, at rest.
        prop_assert!((slow.target() - orig.target()).length() < 1e-9);
        prop_assert!((slow.position(slow.total_time()) - orig.target()).length() < 1e-6);
        // Once the rate has fallen (speed / amax at most), no faster than the limit
        // (finite differences of the positions, not the warp's velocity).
        let settle = orig.first().velocity(0.0).length().max(l.vmax) / l.amax;
        let dt = 1e-3;
        let mut t = settle;
        while t + dt < slow.total_time() {
            let v = (slow.position(t + dt) - slow.position(t)).length() / dt;
            prop_assert!(v <= vmax * 1.02 + 0.03, "t {t}: {v} m/s over {vmax}");
            t += 0.01;
        }
    }

    #[test]
    fn an_emergency_brake_stops_on_the_path(
        s0 in (-3.0..3.0, -3.0..3.0), v0 in (-3.0..3.0, -3.0..3.0),
        idest in (-3.0..3.0, -3.0..3.0), dest in (-3.0..3.0, -3.0..3.0),
        t_switch in 0.0..2.0,
    ) {
        let l = Limits::new(3.0, 3.0).unwrap();
        let Some(orig) = two_part(s0, v0, idest, dest, t_switch, l) else { return Ok(()) };
        let stop = brake_along(orig, l);
        check_follows(&orig, &stop)?;
        // At rest within vmax / amax, where it stays.
        let end = stop.total_time();
        prop_assert!(end <= l.vmax / l.amax + 1e-9, "stops after {end} s");
        let rest = stop.position(end);
        prop_assert!((stop.position(end + 1.0) - rest).length() < 1e-9);
        prop_assert!(stop.velocity(end + 0.5).length() < 1e-9);
        // Never faster than the original ever is (finite differences of positions).
        let dt = 1e-3;
        let speed = |c: &Composed2d, t: f64| (c.position(t + dt) - c.position(t)).length() / dt;
        let peak = (0..=(orig.total_time() / 0.01) as usize)
            .map(|i| speed(&orig, i as f64 * 0.01))
            .fold(0.0, f64::max);
        let mut t = 0.0;
        while t < end {
            prop_assert!(speed(&stop, t) <= peak + 0.02, "t {t}");
            t += 0.01;
        }
    }
}

//! Property tests of the trajectory crate against independent computations.

mod common;

use core::f64::consts::{FRAC_PI_2, PI, TAU};
use proptest::prelude::*;
use sslplan_trajectory::*;

const EPS: f64 = 1e-9;

/// `cases` per property, unless `PROPTEST_CASES` asks for another number (longer runs).
fn config(cases: u32) -> ProptestConfig {
    let base = ProptestConfig::default();
    if std::env::var_os("PROPTEST_CASES").is_some() {
        base
    } else {
        ProptestConfig { cases, ..base }
    }
}

/// Positions in a generous field, with exact zeros and tiny values mixed in.
fn coord() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => -20.0..20.0f64,
        1 => Just(0.0),
        1 => -1e-3..1e-3f64,
    ]
}

/// Velocities up to 6 m/s (beyond the limits too), with exact zeros.
fn vel() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => -6.0..6.0f64,
        1 => Just(0.0),
    ]
}

fn limits() -> impl Strategy<Value = Limits> {
    (0.1..8.0f64, 0.1..10.0f64).prop_map(|(v, a)| Limits::new(v, a).unwrap())
}

/// Checks the structural properties of one 1D trajectory: parts continuous, total time the
/// sum of the parts, |a| in {0, amax}, |v| <= max(vmax, |v0| - amax t), end at rest on
/// the target, clamped outside [0, T].
fn check_1d(
    t: &Traj1d,
    s0: f64,
    v0: f64,
    s1: f64,
    vmax: f64,
    amax: f64,
) -> Result<(), TestCaseError> {
    check_1d_rel(t, s0, v0, s1, vmax, amax, 1e-12)
}

/// [`check_1d`] with limits known to a relative tolerance `rel`.
fn check_1d_rel(
    t: &Traj1d,
    s0: f64,
    v0: f64,
    s1: f64,
    vmax: f64,
    amax: f64,
    rel: f64,
) -> Result<(), TestCaseError> {
    let parts = t.parts();
    prop_assert!(!parts.is_empty() && parts.len() <= MAX_PARTS);
    prop_assert_eq!(parts[0].t_start, 0.0);
    prop_assert!((parts[0].s - s0).abs() <= EPS && (parts[0].v - v0).abs() <= EPS);
    let total = t.total_time();
    prop_assert!(total.is_finite() && total >= 0.0);
    let mut sum = 0.0;
    for (i, p) in parts.iter().enumerate() {
        let end = parts.get(i + 1).map_or(total, |n| n.t_start);
        let dt = end - p.t_start;
        prop_assert!(dt >= 0.0, "negative part duration {dt}");
        sum += dt;
        prop_assert!(
            p.a == 0.0 || (p.a.abs() - amax).abs() <= rel * amax,
            "a = {}",
            p.a
        );
        let (s_end, v_end) = (p.s + p.v * dt + 0.5 * p.a * dt * dt, p.v + p.a * dt);
        match parts.get(i + 1) {
            Some(n) => {
                prop_assert!(
                    (s_end - n.s).abs() <= EPS,
                    "position jump {} -> {}",
                    s_end,
                    n.s
                );
                prop_assert!(
                    (v_end - n.v).abs() <= EPS,
                    "velocity jump {} -> {}",
                    v_end,
                    n.v
                );
            }
            None => {
                prop_assert!((s_end - s1).abs() <= EPS, "ends at {s_end}, target {s1}");
                prop_assert!(v_end.abs() <= EPS, "ends moving at {v_end}");
            }
        }
    }
    prop_assert!((sum - total).abs() <= 1e-12 * (1.0 + total));
    for i in 0..=50 {
        let tt = total * i as f64 / 50.0;
        let st = t.state(tt);
        let bound = vmax.max(v0.abs() - amax * tt) * (1.0 + rel);
        prop_assert!(
            st.vel.abs() <= bound + EPS,
            "|v({tt})| = {} > {bound}",
            st.vel
        );
        prop_assert!(st.acc.abs() <= amax * (1.0 + rel));
    }
    let before = t.state(-1.0);
    prop_assert!((before.pos - s0).abs() <= EPS && (before.vel - v0).abs() <= EPS);
    let after = t.state(total + 1.0);
    prop_assert_eq!((after.pos, after.vel, after.acc), (s1, 0.0, 0.0));
    let at_end = t.state(total);
    prop_assert_eq!((at_end.pos, at_end.vel), (s1, 0.0));
    let nan = t.state(f64::NAN);
    prop_assert!(nan.pos.is_finite() && nan.vel.is_finite());
    Ok(())
}

/// The 2D reference: plain 60-step bisection over alpha in [0, pi/2] on the time difference
/// of the two axes, each a 1D trajectory with its share of the limits (the shared baseline).
fn bisection_2d(s0: DVec2, v0: DVec2, s1: DVec2, l: Limits) -> f64 {
    sslplan_traj_testkit::bisection_total_time(s0, v0, s1, l).unwrap()
}

/// The fastest synchronized split by brute force: the time difference on a dense grid of
/// alpha, every sign change refined by bisection, the root with the shortest total time.
/// Returns that total time, or None when there is no sign change.
fn fastest_root_2d(s0: DVec2, v0: DVec2, s1: DVec2, l: Limits, grid: usize) -> Option<f64> {
    let axis = |s0: f64, v0: f64, s1: f64, share: f64| {
        let share = share.max(1e-12);
        Traj1d::new_unclamped(
            s0,
            v0,
            s1,
            Limits::new(l.vmax * share, l.amax * share).unwrap(),
        )
        .unwrap()
        .total_time()
    };
    let times = |alpha: f64| {
        (
            axis(s0.x, v0.x, s1.x, alpha.cos()),
            axis(s0.y, v0.y, s1.y, alpha.sin()),
        )
    };
    let diff = |alpha: f64| {
        let (tx, ty) = times(alpha);
        tx - ty
    };
    let mut best: Option<f64> = None;
    let mut prev = (0.0, diff(0.0));
    for i in 1..=grid {
        let a = FRAC_PI_2 * i as f64 / grid as f64;
        let d = diff(a);
        if (prev.1 <= 0.0) != (d <= 0.0) {
            let (mut lo, mut hi) = (prev.0, a);
            let rising = prev.1 < d;
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if (diff(mid) > 0.0) == rising {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            let (tx, ty) = times(0.5 * (lo + hi));
            let total = tx.max(ty);
            best = Some(best.map_or(total, |b: f64| b.min(total)));
        }
        prev = (a, d);
    }
    best
}

fn clamp_2d(v0: DVec2, vmax: f64) -> DVec2 {
    let s = v0.length();
    if s > vmax && s < vmax + OVERSPEED_CLAMP {
        v0 * (vmax / s)
    } else {
        v0
    }
}

proptest! {
    #![proptest_config(config(512))]

    #[test]
    fn one_d_structure(s0 in coord(), v0 in vel(), s1 in coord(), l in limits()) {
        let t = Traj1d::new_unclamped(s0, v0, s1, l).unwrap();
        check_1d(&t, s0, v0, s1, l.vmax, l.amax)?;
    }

    /// Time-optimal: equal to the minimum time from the envelope reachability bisection.
    #[test]
    fn one_d_time_optimal(s0 in coord(), v0 in vel(), s1 in coord(), l in limits()) {
        let t = Traj1d::new_unclamped(s0, v0, s1, l).unwrap();
        let reference = common::min_time_1d(s1 - s0, v0, l.vmax, l.amax);
        prop_assert!(
            (t.total_time() - reference).abs() <= 1e-7 * (1.0 + reference),
            "solver {} vs reference {}", t.total_time(), reference
        );
    }

    /// Start speeds above vmax by less than OVERSPEED_CLAMP behave as if exactly vmax.
    #[test]
    fn one_d_overspeed_clamp(s0 in coord(), over in 0.0..0.199f64, neg in any::<bool>(), s1 in coord(), l in limits()) {
        let v0 = if neg { -(l.vmax + over) } else { l.vmax + over };
        let t = Traj1d::new(s0, v0, s1, l).unwrap();
        let v_clamped = l.vmax.copysign(v0);
        check_1d(&t, s0, v_clamped, s1, l.vmax, l.amax)?;
        let reference = common::min_time_1d(s1 - s0, v_clamped, l.vmax, l.amax);
        prop_assert!((t.total_time() - reference).abs() <= 1e-7 * (1.0 + reference));
    }

    #[test]
    fn two_d_properties(
        sx in coord(), sy in coord(), vx in vel(), vy in vel(), tx in coord(), ty in coord(),
        l in limits(),
    ) {
        let (s0, v0, s1) = (DVec2::new(sx, sy), DVec2::new(vx, vy), DVec2::new(tx, ty));
        let t = Traj2d::new(s0, v0, s1, l).unwrap();
        let v = clamp_2d(v0, l.vmax);
        let alpha = t.alpha();
        prop_assert!((0.0..=FRAC_PI_2).contains(&alpha));
        let x_rest = s0.x == s1.x && v.x == 0.0;
        let y_rest = s0.y == s1.y && v.y == 0.0;
        // Each axis is a valid 1D trajectory under its share of the limits (alpha is
        // reported to about 1e-16 rad, so a tiny share is known to about 1e-16 absolute).
        let share_x = alpha.cos().max(1e-12);
        let share_y = alpha.sin().max(1e-12);
        let rel_x = 1e-9 + 1e-15 / share_x;
        let rel_y = 1e-9 + 1e-15 / share_y;
        check_1d_rel(t.x(), s0.x, v.x, s1.x, l.vmax * share_x, l.amax * share_x, rel_x)?;
        check_1d_rel(t.y(), s0.y, v.y, s1.y, l.vmax * share_y, l.amax * share_y, rel_y)?;
        // |a| <= amax in the plane.
        for i in 0..=40 {
            let st = t.state(t.total_time() * i as f64 / 40.0);
            prop_assert!(st.acc.length() <= l.amax * (1.0 + 1e-9));
        }
        // End state.
        let end = t.state(t.total_time());
        prop_assert!((end.pos - s1).length() <= EPS && end.vel.length() <= EPS);
        // Synchronized, except for the exact degenerate cases.
        if !x_rest && !y_rest {
            let err = (t.x().total_time() - t.y().total_time()).abs();
            prop_assert!(err <= 1e-6, "sync error {err}");
        }
        if x_rest && y_rest {
            // Already at rest on the target: nothing to do, whatever the split.
            prop_assert_eq!(t.total_time(), 0.0);
        }
        if x_rest && !y_rest {
            prop_assert_eq!(alpha, FRAC_PI_2);
            prop_assert!(t.x().parts().iter().all(|p| p.s == s0.x && p.v == 0.0 && p.a == 0.0));
        }
        if y_rest && !x_rest {
            prop_assert_eq!(alpha, 0.0);
            prop_assert!(t.y().parts().iter().all(|p| p.s == s0.y && p.v == 0.0 && p.a == 0.0));
        }
        // Never slower than the plain bisection.
        let bis = bisection_2d(s0, v, s1, l);
        prop_assert!(t.total_time() <= bis + 1e-6, "total {} > bisection {}", t.total_time(), bis);
        // Never faster than either axis alone with the full limits (independent reference).
        // Only meaningful for start speeds within vmax: an axis braking from far above vmax
        // with a share of amax brakes later than one with all of it.
        if v.length() <= l.vmax {
            let fx = common::min_time_1d(s1.x - s0.x, v.x, l.vmax, l.amax);
            let fy = common::min_time_1d(s1.y - s0.y, v.y, l.vmax, l.amax);
            prop_assert!(t.total_time() >= fx.max(fy) - 1e-7 * (1.0 + fx.max(fy)),
                "total {} below single-axis {} / {}", t.total_time(), fx, fy);
        }
    }

    /// Several roots: never slower than the fastest root a dense scan finds.
    #[test]
    fn two_d_fastest_root(
        sx in coord(), sy in coord(), vx in vel(), vy in vel(), tx in coord(), ty in coord(),
        l in limits(),
    ) {
        let (s0, v0, s1) = (DVec2::new(sx, sy), DVec2::new(vx, vy), DVec2::new(tx, ty));
        let t = Traj2d::new(s0, v0, s1, l).unwrap();
        if let Some(best) = fastest_root_2d(s0, clamp_2d(v0, l.vmax), s1, l, 400) {
            prop_assert!(t.total_time() <= best + 1e-6, "total {} > fastest root {}", t.total_time(), best);
        }
    }

    #[test]
    fn orientation_wraps(s0 in -20.0..20.0f64, v0 in -10.0..10.0f64, s1 in -20.0..20.0f64, l in limits()) {
        let t = TrajOrientation::new(s0, v0, s1, l).unwrap();
        let start = t.unwrapped().parts()[0].s;
        let target = t.unwrapped().target();
        // Independent short-way distance: the representative of s1 - s0 nearest to zero.
        let raw = s1 - s0;
        let k = (raw / TAU).round();
        let mut short = raw - k * TAU;
        if short <= -PI { short += TAU; }
        if short > PI { short -= TAU; }
        prop_assert!((target - start - short).abs() <= 1e-9, "turns {} not {}", target - start, short);
        let v = if v0.abs() > l.vmax && v0.abs() < l.vmax + OVERSPEED_CLAMP { l.vmax.copysign(v0) } else { v0 };
        let reference = common::min_time_1d(short, v, l.vmax, l.amax);
        prop_assert!((t.total_time() - reference).abs() <= 1e-7 * (1.0 + reference));
        for i in 0..=20 {
            let a = t.position(t.total_time() * i as f64 / 20.0);
            prop_assert!(a > -PI && a <= PI, "angle {a} not wrapped");
        }
        let end = t.position(t.total_time() + 1.0);
        let diff = wrap_angle(end - s1);
        prop_assert!(diff.abs() <= 1e-9);
    }

    #[test]
    fn wrap_angle_range(a in prop_oneof![-1e3..1e3f64, -1e12..1e12f64, Just(PI), Just(-PI), Just(0.0)]) {
        let w = wrap_angle(a);
        prop_assert!(w > -PI && w <= PI, "{a} -> {w}");
        let turns = (a - w) / TAU;
        prop_assert!((turns - turns.round()).abs() <= 1e-9 * (1.0 + a.abs()));
    }

    #[test]
    fn composition_continuity(
        sx in coord(), sy in coord(), vx in -3.0..3.0f64, vy in -3.0..3.0f64,
        ax in coord(), ay in coord(), bx in coord(), by in coord(),
        frac in 0.0..1.0f64, l in limits(),
    ) {
        let first = Traj2d::new(DVec2::new(sx, sy), DVec2::new(vx, vy), DVec2::new(ax, ay), l).unwrap();
        let ts = frac * first.total_time();
        let dest = DVec2::new(bx, by);
        let c = Composed2d::new(first, ts, dest, l).unwrap();
        prop_assert_eq!(c.t_switch(), ts);
        let second = c.second().unwrap();
        let before = first.state(ts);
        let after = c.state(ts);
        prop_assert!((before.pos - after.pos).length() <= EPS);
        let clamped = clamp_2d(before.vel, l.vmax);
        prop_assert!((clamped - after.vel).length() <= EPS);
        prop_assert!((c.total_time() - (ts + second.total_time())).abs() <= 1e-12 * (1.0 + c.total_time()));
        let end = c.state(c.total_time());
        prop_assert!((end.pos - dest).length() <= EPS && end.vel.length() <= EPS);
        prop_assert_eq!(c.target(), dest);
        // Before the switch the composition is the first trajectory.
        let mid = c.state(0.5 * ts);
        prop_assert_eq!(mid, first.state(0.5 * ts));
    }

    /// Any input gives an error or a trajectory whose states are all finite; inputs within
    /// the supported range always give a trajectory.
    #[test]
    fn extreme_inputs_never_nan(
        s0 in prop_oneof![any::<f64>(), -1e300..1e300f64, -1e6..1e6f64],
        v0 in prop_oneof![any::<f64>(), -1e300..1e300f64, -1e6..1e6f64],
        s1 in prop_oneof![any::<f64>(), -1e300..1e300f64, -1e6..1e6f64],
        vmax in prop_oneof![any::<f64>(), 1e-300..1e300f64, 1e-15..1e15f64, 1e-15..1e-10f64],
        amax in prop_oneof![any::<f64>(), 1e-300..1e300f64, 1e-15..1e15f64, 1e-15..1e-10f64],
    ) {
        let in_range = |x: f64| x.abs() <= MAX_MAGNITUDE;
        let limit_ok = |x: f64| (MIN_LIMIT..=MAX_LIMIT).contains(&x);
        match Limits::new(vmax, amax) {
            Err(_) => prop_assert!(!(limit_ok(vmax) && limit_ok(amax))),
            Ok(l) => {
                let all_in = in_range(s0) && in_range(v0) && in_range(s1);
                let r1 = Traj1d::new(s0, v0, s1, l);
                prop_assert_eq!(r1.is_ok(), all_in);
                if let Ok(t) = r1 {
                    for f in [0.0, 0.3, 0.7, 1.0] {
                        let st = t.state(t.total_time() * f);
                        prop_assert!(st.pos.is_finite() && st.vel.is_finite() && st.acc.is_finite());
                    }
                }
                let r2 = Traj2d::new(DVec2::new(s0, v0), DVec2::new(v0, s1), DVec2::new(s1, s0), l);
                prop_assert_eq!(r2.is_ok(), all_in);
                if let Ok(t) = r2 {
                    prop_assert!(t.total_time().is_finite());
                    for f in [0.0, 0.3, 0.7, 1.0] {
                        let st = t.state(t.total_time() * f);
                        prop_assert!(st.pos.is_finite() && st.vel.is_finite() && st.acc.is_finite());
                    }
                }
            }
        }
    }
}

#[test]
fn bad_input_is_an_error() {
    let l = Limits::new(3.0, 3.0).unwrap();
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert!(Traj1d::new(bad, 0.0, 1.0, l).is_err());
        assert!(Traj1d::new(0.0, bad, 1.0, l).is_err());
        assert!(Traj1d::new(0.0, 0.0, bad, l).is_err());
        assert!(TrajOrientation::new(bad, 0.0, 1.0, l).is_err());
        assert!(TrajOrientation::new(0.0, bad, 1.0, l).is_err());
        assert!(TrajOrientation::new(0.0, 0.0, bad, l).is_err());
        for i in 0..6 {
            let mut v = [0.0; 6];
            v[i] = bad;
            let r = Traj2d::new(
                DVec2::new(v[0], v[1]),
                DVec2::new(v[2], v[3]),
                DVec2::new(v[4], v[5]),
                l,
            );
            assert!(matches!(r, Err(TrajError::NonFinite { .. })), "{i}: {r:?}");
        }
        assert!(Limits::new(bad, 1.0).is_err());
        assert!(Limits::new(1.0, bad).is_err());
        let first = Traj2d::new(DVec2::ZERO, DVec2::ZERO, DVec2::ONE, l).unwrap();
        assert!(Composed2d::new(first, bad, DVec2::ONE, l).is_err());
        assert!(Composed2d::new(first, 0.5, DVec2::new(bad, 0.0), l).is_err());
    }
    for bad in [0.0, -1.0, -0.0] {
        assert!(matches!(
            Limits::new(bad, 1.0),
            Err(TrajError::InvalidLimit { name: "vmax", .. })
        ));
        assert!(matches!(
            Limits::new(1.0, bad),
            Err(TrajError::InvalidLimit { name: "amax", .. })
        ));
    }
    // Limits built by hand are validated too.
    let raw = Limits {
        vmax: -1.0,
        amax: 1.0,
    };
    assert!(Traj1d::new(0.0, 0.0, 1.0, raw).is_err());
    assert!(Traj2d::new(DVec2::ZERO, DVec2::ZERO, DVec2::ONE, raw).is_err());
    // Values that would overflow are an error, not a NaN trajectory.
    assert!(matches!(
        Traj1d::new(-f64::MAX, 0.0, f64::MAX, l),
        Err(TrajError::OutOfRange { name: "s0", .. })
    ));
    assert!(Limits::new(1e300, 1.0).is_err());
    assert!(Limits::new(1.0, 1e-300).is_err());
}

/// A case with two roots found by the benchmark: the Newton root at tan alpha ~ 14.1
/// (4.1805 s) and a faster one past the x axis's dip at tan alpha ~ 27.5 (4.1740 s).
#[test]
fn two_roots_the_faster_wins() {
    let l = Limits::new(3.0, 3.0).unwrap();
    let (s0, v0, s1) = (
        DVec2::new(-0.18853528015592858, -2.019652607916864),
        DVec2::new(-0.44489585719819175, -2.600140576941484),
        DVec2::new(-1.0957539691709428, 3.7682391636109003),
    );
    let t = Traj2d::new(s0, v0, s1, l).unwrap();
    let best = fastest_root_2d(s0, v0, s1, l, 4000).unwrap();
    assert!(
        (t.total_time() - best).abs() < 1e-6,
        "{} vs {}",
        t.total_time(),
        best
    );
    assert!(t.total_time() < 4.178, "{}", t.total_time());
    assert!((t.x().total_time() - t.y().total_time()).abs() < 1e-6);
}

#[test]
fn orientation_takes_the_short_way_across_pi() {
    let l = Limits::new(10.0, 20.0).unwrap();
    let t = TrajOrientation::new(3.0, 0.0, -3.0, l).unwrap();
    // -3 is 2 pi - 6 = 0.283 rad ahead of 3, not 6 rad behind.
    let turn = t.unwrapped().target() - t.unwrapped().parts()[0].s;
    assert!((turn - (TAU - 6.0)).abs() < 1e-12);
    assert!(t.velocity(0.1 * t.total_time()) > 0.0);
    assert!((t.position(t.total_time()) - -3.0).abs() < 1e-12);
    // Halfway the angle has crossed pi and is reported wrapped.
    assert!(t.position(0.75 * t.total_time()) < 0.0);
}

#[test]
fn composition_without_switch_is_the_first() {
    let l = Limits::new(3.0, 3.0).unwrap();
    let first = Traj2d::new(DVec2::ZERO, DVec2::X, DVec2::new(2.0, 1.0), l).unwrap();
    let c = Composed2d::single(first);
    assert_eq!(c.total_time(), first.total_time());
    assert_eq!(c.state(0.3), first.state(0.3));
    // t_switch beyond the end is clamped to the end: the second starts at rest on A's target.
    let c = Composed2d::new(first, 1e9, DVec2::ZERO, l).unwrap();
    assert_eq!(c.t_switch(), first.total_time());
}

/// Both axes at rest on the target: zero time and a finite split (was a test/code mismatch
/// found with many proptest cases).
#[test]
fn at_rest_on_target_is_zero_time() {
    let l = sslplan_trajectory::Limits::new(3.0, 3.0).unwrap();
    let p = sslplan_trajectory::DVec2::new(1.5, -2.0);
    let t = sslplan_trajectory::Traj2d::new(p, sslplan_trajectory::DVec2::ZERO, p, l).unwrap();
    assert_eq!(t.total_time(), 0.0);
    assert!(t.alpha().is_finite());
    assert_eq!(t.position(0.7), p);
}

//! The many-times samplers against an independent evaluation of the parts, and against
//! `state` bit for bit, on sorted and unsorted times (phase starts and the ends included).

use core::f64::consts::TAU;
use proptest::prelude::*;
use sslplan_trajectory::*;

/// Relative tolerance of the comparison with the independent evaluation.
const REL: f64 = 1e-12;

fn coord() -> impl Strategy<Value = f64> {
    prop_oneof![6 => -20.0..20.0f64, 1 => Just(0.0), 1 => -1e-3..1e-3f64]
}

fn vel() -> impl Strategy<Value = f64> {
    prop_oneof![6 => -6.0..6.0f64, 1 => Just(0.0)]
}

fn limits() -> impl Strategy<Value = Limits> {
    (0.1..8.0f64, 0.1..10.0f64).prop_map(|(v, a)| Limits::new(v, a).unwrap())
}

/// Position, velocity, acceleration of `t` at time `time`, from its parts alone: the last
/// part started by the time clamped to `[0, T]`, at rest on the target from `T` on.
fn reference(t: &Traj1d, time: f64) -> [f64; 3] {
    let total = t.total_time();
    let tc = time.clamp(0.0, total);
    if tc >= total {
        return [t.target(), 0.0, 0.0];
    }
    let p = t.parts().iter().rev().find(|p| p.t_start <= tc).unwrap();
    let dt = tc - p.t_start;
    [p.s + p.v * dt + p.a * dt * dt / 2.0, p.v + p.a * dt, p.a]
}

fn close(got: f64, want: f64) -> bool {
    (got - want).abs() <= REL * want.abs().max(1.0)
}

/// Sorted times from before the start to after the end, every part start of `axes` among
/// them; `shuffle` reorders them by the given keys.
fn times(axes: &[&Traj1d], n: usize, shuffle: &[u32]) -> Vec<f64> {
    let total = axes.iter().map(|a| a.total_time()).fold(0.0, f64::max);
    let mut ts: Vec<f64> = (0..n)
        .map(|i| -0.5 + (total + 1.0) * i as f64 / (n - 1) as f64)
        .collect();
    for a in axes {
        ts.extend(a.parts().iter().map(|p| p.t_start));
        ts.push(a.total_time());
    }
    ts.sort_by(f64::total_cmp);
    if !shuffle.is_empty() {
        let mut keyed: Vec<(u32, f64)> = ts
            .iter()
            .enumerate()
            .map(|(i, &t)| (shuffle[i % shuffle.len()].wrapping_mul(i as u32 + 1), t))
            .collect();
        keyed.sort_by_key(|k| k.0);
        ts = keyed.into_iter().map(|k| k.1).collect();
    }
    ts
}

/// The rows `fill` writes for `ts` (2D samplers), one `[pos, vel, acc]` per time.
fn rows_2d(
    ts: &[f64],
    fill: impl FnOnce(&[f64], &mut [f64], &mut [f64], &mut [f64]),
) -> Vec<[[f64; 2]; 3]> {
    let n = ts.len();
    let (mut p, mut v, mut a) = (vec![0.0; 2 * n], vec![0.0; 2 * n], vec![0.0; 2 * n]);
    fill(ts, &mut p, &mut v, &mut a);
    let row = |s: &[f64], i: usize| [s[2 * i], s[2 * i + 1]];
    (0..n)
        .map(|i| [row(&p, i), row(&v, i), row(&a, i)])
        .collect()
}

fn sample_2d(t: &Traj2d, ts: &[f64]) -> Vec<[[f64; 2]; 3]> {
    rows_2d(ts, |ts, p, v, a| Sampler2d::new(t).sample_into(ts, p, v, a))
}

fn sample_1d(s: &Sampler1d, ts: &[f64]) -> Vec<[f64; 3]> {
    let n = ts.len();
    let (mut p, mut v, mut a) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    s.sample_into(ts, &mut p, &mut v, &mut a);
    (0..n).map(|i| [p[i], v[i], a[i]]).collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, ..ProptestConfig::default() })]

    #[test]
    fn sampler_2d_matches_the_parts(
        s0 in (coord(), coord()), v0 in (vel(), vel()), s1 in (coord(), coord()),
        l in limits(), n in 2usize..60, shuffle in prop::collection::vec(any::<u32>(), 0..4),
    ) {
        let t = Traj2d::new(DVec2::new(s0.0, s0.1), DVec2::new(v0.0, v0.1), DVec2::new(s1.0, s1.1), l).unwrap();
        let ts = times(&[t.x(), t.y()], n, &shuffle);
        for (&time, got) in ts.iter().zip(sample_2d(&t, &ts)) {
            let state = t.state(time);
            prop_assert_eq!(got, [state.pos.to_array(), state.vel.to_array(), state.acc.to_array()]);
            for (axis, traj) in [t.x(), t.y()].into_iter().enumerate() {
                let want = reference(traj, time);
                for q in 0..3 {
                    prop_assert!(close(got[q][axis], want[q]), "t {} axis {} q {}: {:?} vs {:?}", time, axis, q, got, want);
                }
            }
        }
    }

    #[test]
    fn sampler_1d_matches_the_parts(
        s0 in coord(), v0 in vel(), s1 in coord(), l in limits(), n in 2usize..60,
        shuffle in prop::collection::vec(any::<u32>(), 0..4),
    ) {
        let t = Traj1d::new(s0, v0, s1, l).unwrap();
        let ts = times(&[&t], n, &shuffle);
        for (&time, got) in ts.iter().zip(sample_1d(&Sampler1d::new(&t), &ts)) {
            let s = t.state(time);
            prop_assert_eq!(got, [s.pos, s.vel, s.acc]);
            let want = reference(&t, time);
            for q in 0..3 {
                prop_assert!(close(got[q], want[q]), "t {}: {:?} vs {:?}", time, got, want);
            }
        }
    }

    #[test]
    fn sampler_orientation_matches_the_parts(
        s0 in -10.0..10.0f64, v0 in vel(), s1 in -10.0..10.0f64, l in limits(), n in 2usize..60,
        shuffle in prop::collection::vec(any::<u32>(), 0..4),
    ) {
        let t = TrajOrientation::new(s0, v0, s1, l).unwrap();
        let ts = times(&[t.unwrapped()], n, &shuffle);
        for (&time, got) in ts.iter().zip(sample_1d(&Sampler1d::orientation(&t), &ts)) {
            let s = t.state(time);
            prop_assert_eq!(got, [s.pos, s.vel, s.acc]);
            let want = reference(t.unwrapped(), time);
            prop_assert!(got[0] > -core::f64::consts::PI && got[0] <= core::f64::consts::PI);
            let turns = (got[0] - want[0]) / TAU;
            prop_assert!((turns - turns.round()).abs() * TAU <= REL * want[0].abs().max(1.0));
            prop_assert!(close(got[1], want[1]) && close(got[2], want[2]));
        }
    }
}

/// NaN samples the start and the infinities the ends, as `state` does; slices of
/// different lengths sample as many times as the shortest holds.
#[test]
fn odd_times_and_lengths() {
    let l = Limits::new(3.0, 3.0).unwrap();
    let t = Traj2d::new(DVec2::ZERO, DVec2::new(1.0, -2.0), DVec2::new(2.0, 1.0), l).unwrap();
    let ts = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.3, f64::NAN];
    let got = sample_2d(&t, &ts);
    for (&time, g) in ts.iter().zip(&got) {
        let s = t.state(time);
        assert_eq!(*g, [s.pos.to_array(), s.vel.to_array(), s.acc.to_array()]);
    }
    assert_eq!(
        sample_2d(&t, &[f64::NAN])[0][0],
        t.state(0.0).pos.to_array()
    );
    let (mut p, mut v, mut a) = ([9.0; 6], [9.0; 5], [9.0; 6]);
    Sampler2d::new(&t).sample_into(&[0.1, 0.2, 0.3], &mut p, &mut v, &mut a);
    assert_eq!(p[2..4], t.state(0.2).pos.to_array());
    assert_eq!(p[4..], [9.0; 2]);
    assert_eq!(v[4], 9.0);
}

fn sample_composed(t: &Composed2d, ts: &[f64]) -> Vec<[[f64; 2]; 3]> {
    rows_2d(ts, |ts, p, v, a| {
        SamplerComposed2d::new(t).sample_into(ts, p, v, a)
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 500, ..ProptestConfig::default() })]

    /// Single, two-part and slowed compositions, on times around the switch and the ends in
    /// any order (more than one run of the sampler's buffers): `state` bit for bit.
    #[test]
    fn sampler_composed_matches_state(
        s0 in (coord(), coord()), v0 in (vel(), vel()), s1 in (coord(), coord()),
        s2 in (coord(), coord()), l in limits(), switch in 0.0..1.2f64, two in any::<bool>(),
        warp in prop::option::of((0.0..1.0f64, 0.1..20.0f64)),
        n in 2usize..400, shuffle in prop::collection::vec(any::<u32>(), 0..4),
    ) {
        let first = Traj2d::new(DVec2::new(s0.0, s0.1), DVec2::new(v0.0, v0.1), DVec2::new(s1.0, s1.1), l).unwrap();
        let mut c = if two {
            Composed2d::new(first, switch * first.total_time(), DVec2::new(s2.0, s2.1), l).unwrap()
        } else {
            Composed2d::single(first)
        };
        if let Some(w) = warp.and_then(|(rate, fall)| TimeWarp::new(rate, fall)) {
            c = c.slowed(w);
        }
        let mut axes = vec![first.x(), first.y()];
        if let Some(s) = c.second() {
            axes.extend([s.x(), s.y()]);
        }
        let mut ts = times(&axes, n, &shuffle);
        ts.extend([c.t_switch(), c.total_time(), c.total_time() + 1.0, -1.0]);
        // The warped clock runs longer than the path's: times over all of it too.
        let total = c.total_time();
        if total.is_finite() {
            ts.extend((0..50).map(|i| total * f64::from(i) / 49.0));
        }
        for (&time, got) in ts.iter().zip(sample_composed(&c, &ts)) {
            let s = c.state(time);
            prop_assert_eq!(got, [s.pos.to_array(), s.vel.to_array(), s.acc.to_array()], "t {}", time);
        }
    }
}

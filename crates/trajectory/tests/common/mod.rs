//! Independent computations the property tests compare against. Nothing here calls the
//! crate's solver formulas.

#![allow(dead_code)]

/// Area under the upper velocity envelope of all feasible profiles of duration `t_end`:
/// `g(t) = min(v0 + a t, max(vmax, |v0| - a t), a (t_end - t))` (start at `v0`, speed at most
/// `vmax` except while braking from `|v0| > vmax` at `a`, at rest at `t_end`). `g` is
/// piecewise linear with kinks where two of its lines cross, so the trapezoid rule between
/// those crossings is exact.
pub fn upper_envelope_distance(t_end: f64, v0: f64, vmax: f64, a: f64) -> f64 {
    let g = |t: f64| {
        (v0 + a * t)
            .min(vmax.max(v0.abs() - a * t))
            .min(a * (t_end - t))
    };
    let mut ts = [
        0.0,
        t_end,
        (vmax - v0) / a,
        (v0.abs() - v0) / (2.0 * a),
        (a * t_end - v0) / (2.0 * a),
        (v0.abs() - vmax) / a,
        t_end - vmax / a,
    ];
    for t in ts.iter_mut() {
        *t = t.clamp(0.0, t_end);
    }
    ts.sort_by(f64::total_cmp);
    ts.windows(2)
        .map(|w| 0.5 * (g(w[0]) + g(w[1])) * (w[1] - w[0]))
        .sum()
}

/// Can the axis be at rest at displacement `d` after exactly `t` seconds?
/// The set of such displacements is the interval between the lower and upper envelopes'
/// distances (the envelopes are feasible profiles and the constraints are convex).
pub fn reachable_at_rest(d: f64, v0: f64, vmax: f64, a: f64, t: f64) -> bool {
    if a * t < v0.abs() {
        return false;
    }
    let hi = upper_envelope_distance(t, v0, vmax, a);
    let lo = -upper_envelope_distance(t, -v0, vmax, a);
    let slack = 1e-12 * (1.0 + d.abs());
    d >= lo - slack && d <= hi + slack
}

/// Minimum time to rest at displacement `d` from velocity `v0` (1D), by bisection on the
/// time over [`reachable_at_rest`] (reachable sets grow with time: one can wait at rest).
pub fn min_time_1d(d: f64, v0: f64, vmax: f64, a: f64) -> f64 {
    let mut lo = 0.0;
    let mut hi = (v0.abs() / a).max(1e-3);
    let mut grow = 0;
    while !reachable_at_rest(d, v0, vmax, a, hi) && grow < 200 {
        lo = hi;
        hi *= 2.0;
        grow += 1;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if reachable_at_rest(d, v0, vmax, a, mid) {
            hi = mid;
        } else {
            lo = mid;
        }
        if hi - lo <= 1e-14 * hi {
            break;
        }
    }
    hi
}

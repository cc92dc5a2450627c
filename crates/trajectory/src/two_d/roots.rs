//! The fastest of several roots of the time difference (the verified search).
//!
//! **Several roots.** Where `T_x - T_y` has several roots, the one with the shortest total
//! time is taken. `T(k)` is non-increasing in `k` (a larger share allows every motion a
//! smaller one does) except for an axis that starts towards its target faster than its
//! share of `vmax` and brakes into a cruise: there `T = u/(k amax) + d/(k vmax) -
//! u^2/(2 k^2 amax vmax)`, which increases with `k` on `k in [u^2/(2 amax d),
//! u^2/(u vmax + d amax)]` (non-empty when `d > u vmax / amax`). Outside these "dip"
//! intervals the time difference increases with `alpha`; at every share from the dip down
//! the axis takes at least `2 d / u`, the time of braking uniformly onto the target. So the
//! root found is provably the fastest when (checked without divisions, [`only_root`]): no
//! axis has a dip; or one has and the root lies past it (the only root on its monotone
//! side; the others are slower, since the other axis's time is monotone); or the root lies
//! before the dips and `2 d / u` exceeds its total time for each dip. Otherwise every
//! monotone piece between the dip ends is searched: Newton where the time difference is
//! monotone, branch and bound where both axis times move the same way (each interval is
//! bounded by the axis times at its ends), and the fastest root wins. About 2% of random
//! field requests take this path.

use super::search::{
    exp_step, first_guess, Eval, Synchronization, MAX_ITER, SYNC_TOL, TAN_MAX, TAN_MIN, TAN_REL,
};
use crate::one_d::{Axis, InvLimits};
use glam::DVec2;

impl Synchronization {
    /// The fastest root of the time difference in `[a, b]` where both axis times move in
    /// the same direction (`decreasing`: both decrease with alpha, so the rightmost root is
    /// the fastest; else both increase and the leftmost is). Branch and bound on the bounds
    /// that monotonicity gives; returns `None` when there is no root.
    fn search_same_direction(&self, a: Eval, b: Eval, decreasing: bool) -> Option<Eval> {
        const DEPTH: usize = 64;
        let mut stack = [(a, b); DEPTH];
        let mut n = 1;
        let mut evals = 0;
        while n > 0 {
            n -= 1;
            let (l, r) = stack[n];
            // Bounds of tx - ty on [l, r].
            let (tx_lo, tx_hi) = (l.tx.min(r.tx), l.tx.max(r.tx));
            let (ty_lo, ty_hi) = (l.ty.min(r.ty), l.ty.max(r.ty));
            let (f_lo, f_hi) = (tx_lo - ty_hi, tx_hi - ty_lo);
            if f_lo > 0.0 || f_hi < 0.0 {
                continue;
            }
            if f_hi - f_lo <= SYNC_TOL || r.tan - l.tan <= TAN_REL * r.tan || evals >= 4 * MAX_ITER
            {
                // |tx - ty| <= f_hi - f_lo everywhere in here: take the better end.
                return Some(if l.f().abs() <= r.f().abs() { l } else { r });
            }
            let m = self.eval(crate::sqrt(l.tan * r.tan));
            evals += 1;
            if n + 2 > DEPTH {
                return Some(m);
            }
            // Push the half to search second first.
            if decreasing {
                stack[n] = (l, m);
                stack[n + 1] = (m, r);
            } else {
                stack[n] = (m, r);
                stack[n + 1] = (l, m);
            }
            n += 2;
        }
        None
    }

    /// Every monotone piece between the sorted `bounds` is searched; the fastest root wins.
    /// `x_dip` and `y_dip` are the `tan alpha` intervals where the x time decreases and the
    /// y time increases with alpha.
    fn search_pieces(
        &self,
        bounds: &[f64],
        x_dip: Option<(f64, f64)>,
        y_dip: Option<(f64, f64)>,
        guess: f64,
        known: Option<Eval>,
    ) -> Eval {
        let inside = |dip: Option<(f64, f64)>, t: f64| dip.is_some_and(|(a, b)| t > a && t < b);
        let mut best: Option<Eval> = known;
        let mut left = self.eval(bounds[0]);
        let first = left;
        for &bp in &bounds[1..] {
            let right = self.eval(bp);
            let (l, r) = (left, right);
            left = right;
            if r.tan <= l.tan {
                continue;
            }
            // A root here takes at least max(min tx, min ty) on this piece.
            let floor = l.tx.min(r.tx).max(l.ty.min(r.ty));
            if best.is_some_and(|b| floor >= b.total()) {
                continue;
            }
            let mid = crate::sqrt(l.tan * r.tan);
            let x_falls = inside(x_dip, mid);
            let y_rises = inside(y_dip, mid);
            if x_falls == y_rises && known.is_some_and(|k| k.tan >= l.tan && k.tan <= r.tan) {
                // A monotone piece has one root at most: the known one, already counted.
                continue;
            }
            let found = if x_falls == y_rises {
                // Monotone: increasing when neither dips, decreasing when both do.
                let rising = !x_falls;
                let (gl, gr) = if rising {
                    (l.f(), r.f())
                } else {
                    (-l.f(), -r.f())
                };
                if gl.abs() <= SYNC_TOL {
                    Some(l)
                } else if gr.abs() <= SYNC_TOL {
                    Some(r)
                } else if gl < 0.0 && gr > 0.0 {
                    // Start at the guess if it lies here, else one Newton step from the
                    // end nearer to the root.
                    let start = if guess > l.tan && guess < r.tan {
                        guess
                    } else {
                        let e = if gl.abs() <= gr.abs() { &l } else { &r };
                        e.tan * exp_step(e.nz, e.nd)
                    };
                    Some(self.solve_monotone(l.tan, r.tan, start, rising, false))
                } else {
                    None
                }
            } else {
                self.search_same_direction(l, r, x_falls)
            };
            if let Some(e) = found {
                if best.is_none_or(|b| e.total() < b.total()) {
                    best = Some(e);
                }
            }
        }
        match best {
            Some(b) => b,
            // No root: one axis needs less than MIN_SHARE. Give the other one everything.
            None if first.f() >= 0.0 => first,
            None => left,
        }
    }
}

/// The dip interval `[k_c, k_m]` of shares where an axis's time increases with its share
/// (see the module docs), if it is non-empty and below 1.
#[inline]
fn dip(a: &Axis, vmax: f64, amax: f64) -> Option<(f64, f64)> {
    if !(a.u > 0.0 && a.d * amax > a.u * vmax) {
        return None;
    }
    let u2 = a.u * a.u;
    let k_c = u2 / (2.0 * amax * a.d);
    if k_c >= 1.0 {
        return None;
    }
    let k_m = (u2 / (a.u * vmax + a.d * amax)).min(1.0);
    Some((k_c, k_m))
}

/// `tan alpha` for `cos alpha = k` in (0, 1].
#[inline]
fn tan_of_cos(k: f64) -> f64 {
    (crate::sqrt((1.0 - k * k).max(0.0)) / k).clamp(TAN_MIN, TAN_MAX)
}

/// `tan alpha` for `sin alpha = k` in (0, 1].
#[inline]
fn tan_of_sin(k: f64) -> f64 {
    (k / crate::sqrt((1.0 - k * k).max(0.0))).clamp(TAN_MIN, TAN_MAX)
}

/// Where a root's share `k` of one axis lies relative to that axis's dip (module docs),
/// without divisions or branches: `(none, below, above_clear)`, no dip at all; share below
/// the dip (`k < k_c`); share above it (`k > k_m`) with `2 d / u > t`, so that no root
/// from the dip down beats the one at time `t` (the axis takes at least `2 d / u` there).
/// All false: inside the dip, or above it without that bound.
#[inline(always)]
fn dip_side(a: &Axis, k: f64, t: f64, vmax: f64, amax: f64) -> (bool, bool, bool) {
    let u2 = a.u * a.u;
    let ad = amax * a.d;
    // Dip exists: u > 0, d amax > u vmax and k_c = u^2 / (2 amax d) < 1.
    let dip = (a.u > 0.0) & (ad > a.u * vmax) & (u2 < 2.0 * ad);
    let below = dip & (k * 2.0 * ad < u2);
    let above = dip & !below & (k * (a.u * vmax + ad) > u2);
    (!dip, below, above & (2.0 * a.d > t * a.u))
}

/// True when the root with shares `(c, s)` and total time `t` (an upper bound) is provably
/// the fastest root (see the module docs): the x time increases and the y time decreases
/// with alpha except inside their dips, so
/// * without dips the root is the only one;
/// * with one dip, a root past it (share below) is the only one on its monotone side and
///   the others are slower; a root before it (share above) is the only one when the dip
///   side is cleared by the `2 d / u` bound;
/// * with both dips, a root between them (both shares above) when both bounds clear.
///
/// As boolean logic (no jump table to mispredict): one axis without a dip and the other
/// without a dip, below it, or above it and cleared; or both above and cleared.
#[inline]
pub(super) fn only_root(x: &Axis, y: &Axis, c: f64, s: f64, t: f64, vmax: f64, amax: f64) -> bool {
    let (x_none, x_below, x_clear) = dip_side(x, c, t, vmax, amax);
    let (y_none, y_below, y_clear) = dip_side(y, s, t, vmax, amax);
    let x_alone = x_none | x_below | x_clear;
    let y_alone = y_none | y_below | y_clear;
    (y_none & x_alone) | (x_none & y_alone) | (x_clear & y_clear)
}

/// Finds `tan alpha` for the split angle where both axes take the same time, the fastest
/// such one (see the module docs). The verified path behind [`super::search::fast_tan`].
/// With `fast`, the last Newton step is not verified (see [`super::search::SYNC_ACCEPT`]); `known` is a
/// root found before, to beat.
pub(super) fn find_tan(
    s0: DVec2,
    v0: DVec2,
    s1: DVec2,
    vmax: f64,
    amax: f64,
    fast: bool,
    known: Option<Eval>,
) -> f64 {
    let x = Axis::new(s0.x, v0.x, s1.x);
    let y = Axis::new(s0.y, v0.y, s1.y);
    if let Some(tan) = super::search::at_rest_tan(&x, &y) {
        return tan;
    }
    let sync = Synchronization {
        x,
        y,
        l: InvLimits::new(vmax, amax),
    };
    let guess = first_guess(&x, &y, &sync.l);

    let x_dip = dip(&x, vmax, amax).map(|(k_c, k_m)| (tan_of_cos(k_m), tan_of_cos(k_c)));
    let y_dip = dip(&y, vmax, amax).map(|(k_c, k_m)| (tan_of_sin(k_c), tan_of_sin(k_m)));
    // Try to exclude the dips: beyond the start x0 of the x dip the x time is at least
    // 2 d / u (uniform braking onto the target, its minimum there) and the y time at most
    // its value at x0; likewise before the end y1 of the y dip. This needs the y dip left
    // of the x dip (always so when |v0| <= vmax).
    let mut lo = TAN_MIN;
    let mut hi = TAN_MAX;
    let mut excluded = match (x_dip, y_dip) {
        (Some((x0, _)), Some((_, y1))) => y1 <= x0,
        _ => true,
    };
    if let (true, Some((x0, _))) = (excluded, x_dip) {
        if 2.0 * x.d / x.u > sync.ty_at(x0) {
            hi = x0;
        } else {
            excluded = false;
        }
    }
    if let (true, Some((_, y1))) = (excluded, y_dip) {
        if 2.0 * y.d / y.u > sync.tx_at(y1) {
            lo = y1;
        } else {
            excluded = false;
        }
    }
    if excluded && lo < hi {
        if let Some(k) = known.filter(|k| k.tan >= lo && k.tan <= hi) {
            // The only root in [lo, hi], and no root outside.
            return k.tan;
        }
        // The time difference rises on [lo, hi] and changes sign: the only root.
        return sync.solve_monotone(lo, hi, guess, true, fast).tan;
    }
    // General case: search every monotone piece.
    let mut bounds = [TAN_MIN, TAN_MAX, TAN_MAX, TAN_MAX, TAN_MAX, TAN_MAX];
    let mut n = 1;
    for (a, b) in [x_dip, y_dip].into_iter().flatten() {
        bounds[n] = a;
        bounds[n + 1] = b;
        n += 2;
    }
    bounds[n] = TAN_MAX;
    n += 1;
    let bounds = &mut bounds[..n];
    bounds.sort_unstable_by(f64::total_cmp);
    sync.search_pieces(bounds, x_dip, y_dip, guess, known).tan
}

//! Two-dimensional synchronized bang-bang trajectory (Purwin & D'Andrea 2005).
//!
//! # Method
//!
//! Following Purwin and D'Andrea ("Trajectory generation and control for four wheeled
//! omnidirectional vehicles", Robotics and Autonomous Systems 54(1), 2006; the design
//! paper's reference \[6\]), the limits are split between the axes by an angle `alpha`:
//! the x axis gets the share `cos alpha` of `vmax` and `amax`, the y axis `sin alpha`, and
//! `alpha` is chosen so that both 1D trajectories take the same time.
//!
//! The angle is searched as `p = tan(alpha / 2)` in `[0, 1]`, so that
//! `cos alpha = (1 - p^2) / (1 + p^2)` and `sin alpha = 2 p / (1 + p^2)` need no
//! trigonometry. With `T(k)` the time of one axis under the share `k` of the limits
//! (closed form with its derivative `dT/dk` per case, [`Axis::time_and_slope`]), the
//! root of `f(p) = T_x(cos alpha) - T_y(sin alpha)` is found by a safeguarded Newton
//! iteration (Newton steps with a bisection fallback inside a sign bracket), starting from
//! the exact answer of the rest-to-rest problem, `tan alpha = dy' / dx'`, for the
//! displacement `d' = d + v0 |v0| / (2 amax)` that includes the distance needed to brake.
//! It typically converges in two to four evaluations of `f`.
//!
//! Where `f` has several roots, the one with the shortest total time is taken. `T(k)` is
//! non-increasing in `k` (a larger share allows every motion a smaller one does) except for
//! an axis that starts towards its target faster than its share of `vmax` and brakes into
//! a cruise: there `T = u/(k amax) + d/(k vmax) - u^2/(2 k^2 amax vmax)`, which increases
//! with `k` on `k in [u^2/(2 amax d), u^2/(u vmax + d amax)]` (non-empty when
//! `d > u vmax / amax`). Outside these "dip" intervals `f` increases with `alpha` and has
//! a single root. Each dip is first excluded by a bound (inside and beyond it the axis
//! takes at least `2 d / u`, the time of braking uniformly onto the target); when that
//! fails, every monotone piece is searched (Newton where `f` is monotone, branch and bound
//! on the monotone bounds of both axis times where it is not) and the fastest root wins.
//!
//! Degenerate cases are exact: an axis at rest on its target gets no share (`alpha` is 0
//! or pi/2) and the other axis the full limits. An axis whose required share is below
//! `1e-12` is treated the same way (it arrives early, by a negligible margin of time).

use crate::one_d::{Axis, Traj1d};
use crate::{check_finite, Limits, TrajError, OVERSPEED_CLAMP};
use glam::DVec2;

/// Position, velocity and acceleration in the plane at one time (m, m/s, m/s^2).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct State2d {
    /// Position (m).
    pub pos: DVec2,
    /// Velocity (m/s).
    pub vel: DVec2,
    /// Acceleration (m/s^2).
    pub acc: DVec2,
}

/// A synchronized 2D bang-bang trajectory: two [`Traj1d`] whose limits are split by `alpha`
/// (`a_x = amax cos alpha`, `a_y = amax sin alpha`, likewise `vmax`) so that both axes arrive
/// at the same time (within 1e-6 s).
///
/// Each axis obeys its share of the limits, so `|a| <= amax` always. While an axis brakes
/// from a start speed above its share of `vmax`, the speed in the plane can exceed `vmax`
/// (both axes move fast at once), as in Purwin & D'Andrea's method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Traj2d {
    x: Traj1d,
    y: Traj1d,
    /// `tan(alpha / 2)`, in `[0, 1]`.
    p: f64,
}

impl Traj2d {
    /// The synchronized trajectory from `s0` (m) with velocity `v0` (m/s) to rest at `s1` (m).
    /// An initial speed above `vmax` by less than [`OVERSPEED_CLAMP`] is scaled down to
    /// `vmax`.
    ///
    /// Errors: any input NaN or infinite, invalid limits, or numbers so extreme that the
    /// trajectory overflows.
    pub fn new(s0: DVec2, v0: DVec2, s1: DVec2, limits: Limits) -> Result<Self, TrajError> {
        check_finite("s0.x", s0.x)?;
        check_finite("s0.y", s0.y)?;
        check_finite("v0.x", v0.x)?;
        check_finite("v0.y", v0.y)?;
        check_finite("s1.x", s1.x)?;
        check_finite("s1.y", s1.y)?;
        limits.validate()?;
        let v0 = clamp_overspeed_2d(v0, limits.vmax);
        Self::generate(s0, v0, s1, limits.vmax, limits.amax).checked()
    }

    /// Generation without checks or clamping (finite inputs, limits > 0).
    #[inline]
    pub(crate) fn generate(s0: DVec2, v0: DVec2, s1: DVec2, vmax: f64, amax: f64) -> Self {
        let p = find_p(s0, v0, s1, vmax, amax);
        let (c, s) = shares(p);
        Traj2d {
            x: Traj1d::generate(s0.x, v0.x, s1.x, vmax * c, amax * c),
            y: Traj1d::generate(s0.y, v0.y, s1.y, vmax * s, amax * s),
            p,
        }
    }

    #[inline]
    pub(crate) fn checked(self) -> Result<Self, TrajError> {
        self.x.checked()?;
        self.y.checked()?;
        Ok(self)
    }

    /// Total duration (s): the later of the two axes.
    #[inline]
    pub fn total_time(&self) -> f64 {
        self.x.total_time().max(self.y.total_time())
    }

    /// The angle (rad, in [0, pi/2]) that splits the limits between the axes.
    #[inline]
    pub fn alpha(&self) -> f64 {
        2.0 * libm::atan(self.p)
    }

    /// The x axis.
    #[inline]
    pub fn x(&self) -> &Traj1d {
        &self.x
    }

    /// The y axis.
    #[inline]
    pub fn y(&self) -> &Traj1d {
        &self.y
    }

    /// Target position (m).
    #[inline]
    pub fn target(&self) -> DVec2 {
        DVec2::new(self.x.target(), self.y.target())
    }

    /// State at time `t` (s); clamped to the start before 0 and to the target at rest after
    /// the end.
    #[inline]
    pub fn state(&self, t: f64) -> State2d {
        let x = self.x.state(t);
        let y = self.y.state(t);
        State2d {
            pos: DVec2::new(x.pos, y.pos),
            vel: DVec2::new(x.vel, y.vel),
            acc: DVec2::new(x.acc, y.acc),
        }
    }

    /// Position at time `t` (m).
    #[inline]
    pub fn position(&self, t: f64) -> DVec2 {
        DVec2::new(self.x.position(t), self.y.position(t))
    }

    /// Velocity at time `t` (m/s).
    #[inline]
    pub fn velocity(&self, t: f64) -> DVec2 {
        DVec2::new(self.x.velocity(t), self.y.velocity(t))
    }

    /// Acceleration at time `t` (m/s^2).
    #[inline]
    pub fn acceleration(&self, t: f64) -> DVec2 {
        DVec2::new(self.x.acceleration(t), self.y.acceleration(t))
    }
}

/// Scales a start velocity whose speed exceeds `vmax` by less than [`OVERSPEED_CLAMP`] down
/// to `vmax`.
#[inline]
pub(crate) fn clamp_overspeed_2d(v0: DVec2, vmax: f64) -> DVec2 {
    let speed = v0.length();
    if speed > vmax && speed < vmax + OVERSPEED_CLAMP {
        v0 * (vmax / speed)
    } else {
        v0
    }
}

/// Smallest share of the limits an axis gets (keeps the 1D limits > 0).
const MIN_SHARE: f64 = 1e-12;
/// The root finder stops once the axis times differ by at most this (s).
const SYNC_TOL: f64 = 1e-9;
/// The bracket in `p` is never narrowed below this.
const P_TOL: f64 = 1e-15;
/// Evaluations of `f` per root search, at most.
const MAX_ITER: usize = 100;

/// The shares `(cos alpha, sin alpha)` of the limits for `p = tan(alpha / 2)`, at least
/// [`MIN_SHARE`] each.
#[inline]
pub(crate) fn shares(p: f64) -> (f64, f64) {
    let q = p * p;
    let inv = 1.0 / (1.0 + q);
    (
        ((1.0 - q) * inv).max(MIN_SHARE),
        (2.0 * p * inv).max(MIN_SHARE),
    )
}

/// One evaluation of both axis times at `p`.
#[derive(Debug, Clone, Copy)]
struct Eval {
    p: f64,
    tx: f64,
    ty: f64,
    /// `d(tx - ty)/dp`.
    df: f64,
}

impl Eval {
    #[inline]
    fn f(&self) -> f64 {
        self.tx - self.ty
    }

    #[inline]
    fn total(&self) -> f64 {
        self.tx.max(self.ty)
    }
}

/// The synchronization problem of one 2D trajectory.
struct Sync {
    x: Axis,
    y: Axis,
    vmax: f64,
    amax: f64,
}

impl Sync {
    #[inline]
    fn eval(&self, p: f64) -> Eval {
        let q = p * p;
        let inv = 1.0 / (1.0 + q);
        let c = (1.0 - q) * inv;
        let s = 2.0 * p * inv;
        let (tx, dtx) = self
            .x
            .time_and_slope(c.max(MIN_SHARE), self.vmax, self.amax);
        let (ty, dty) = self
            .y
            .time_and_slope(s.max(MIN_SHARE), self.vmax, self.amax);
        let dc = if c > MIN_SHARE {
            -4.0 * p * inv * inv
        } else {
            0.0
        };
        let ds = if s > MIN_SHARE {
            2.0 * (1.0 - q) * inv * inv
        } else {
            0.0
        };
        Eval {
            p,
            tx,
            ty,
            df: dtx * dc - dty * ds,
        }
    }

    #[inline]
    fn tx_at(&self, p: f64) -> f64 {
        self.x.time_and_slope(shares(p).0, self.vmax, self.amax).0
    }

    #[inline]
    fn ty_at(&self, p: f64) -> f64 {
        self.y.time_and_slope(shares(p).1, self.vmax, self.amax).0
    }

    /// The root of `f` in `[lo, hi]`, where `f` is monotone (rising: increasing) and
    /// `f(lo)`, `f(hi)` have the signs that bracket a root (assumed, not evaluated).
    /// Safeguarded Newton (Newton steps, bisection when a step leaves the bracket or does
    /// not shrink fast enough). Returns the best evaluation seen.
    fn solve_monotone(&self, mut lo: f64, mut hi: f64, guess: f64, rising: bool) -> Eval {
        let sign = if rising { 1.0 } else { -1.0 };
        let mut p = if guess > lo && guess < hi {
            guess
        } else {
            0.5 * (lo + hi)
        };
        let mut best: Option<Eval> = None;
        let mut step_old = hi - lo;
        let mut step = step_old;
        for _ in 0..MAX_ITER {
            let e = self.eval(p);
            let g = sign * e.f();
            if best.is_none_or(|b| g.abs() < b.f().abs()) {
                best = Some(e);
            }
            if g.abs() <= SYNC_TOL {
                return e;
            }
            if g < 0.0 {
                lo = p;
            } else {
                hi = p;
            }
            if hi - lo <= P_TOL {
                break;
            }
            let dg = sign * e.df;
            let newton = p - g / dg;
            let next = if newton > lo && newton < hi && (2.0 * g).abs() <= (step_old * dg).abs() {
                newton
            } else {
                0.5 * (lo + hi)
            };
            step_old = step;
            step = (next - p).abs();
            p = next;
        }
        // best is always set: the loop runs at least once.
        best.unwrap_or_else(|| self.eval(p))
    }

    /// The fastest root of `f` in `[a, b]` where both axis times move in the same direction
    /// (`decreasing`: both decrease with `p`, so the rightmost root is the fastest; else both
    /// increase and the leftmost is). Branch and bound on the bounds that monotonicity gives;
    /// returns `None` when `f` has no root there.
    fn search_same_direction(&self, a: Eval, b: Eval, decreasing: bool) -> Option<Eval> {
        const DEPTH: usize = 64;
        let mut stack = [(a, b); DEPTH];
        let mut n = 1;
        let mut evals = 0;
        while n > 0 {
            n -= 1;
            let (l, r) = stack[n];
            // Bounds of f = tx - ty on [l, r].
            let (tx_lo, tx_hi) = (l.tx.min(r.tx), l.tx.max(r.tx));
            let (ty_lo, ty_hi) = (l.ty.min(r.ty), l.ty.max(r.ty));
            let (f_lo, f_hi) = (tx_lo - ty_hi, tx_hi - ty_lo);
            if f_lo > 0.0 || f_hi < 0.0 {
                continue;
            }
            if f_hi - f_lo <= SYNC_TOL || r.p - l.p <= P_TOL || evals >= 4 * MAX_ITER {
                // |f| <= f_hi - f_lo everywhere in here: take the better end.
                return Some(if l.f().abs() <= r.f().abs() { l } else { r });
            }
            let m = self.eval(0.5 * (l.p + r.p));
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

    /// Every monotone piece between the sorted `bounds` (including 0 and 1) is searched;
    /// the fastest root wins. `x_dip` and `y_dip` are the `p` intervals where the x time
    /// decreases and the y time increases with `p`.
    fn search_pieces(
        &self,
        bounds: &[f64],
        x_dip: Option<(f64, f64)>,
        y_dip: Option<(f64, f64)>,
        guess: f64,
    ) -> Eval {
        let inside = |dip: Option<(f64, f64)>, p: f64| dip.is_some_and(|(a, b)| p > a && p < b);
        let mut best: Option<Eval> = None;
        let mut left = self.eval(bounds[0]);
        let first = left;
        for &bp in &bounds[1..] {
            let right = self.eval(bp);
            let (l, r) = (left, right);
            left = right;
            if r.p <= l.p {
                continue;
            }
            // A root here takes at least max(min tx, min ty) on this piece.
            let floor = l.tx.min(r.tx).max(l.ty.min(r.ty));
            if best.is_some_and(|b| floor >= b.total()) {
                continue;
            }
            let mid = 0.5 * (l.p + r.p);
            let x_falls = inside(x_dip, mid);
            let y_rises = inside(y_dip, mid);
            let found = if x_falls == y_rises {
                // f monotone: increasing when neither dips, decreasing when both do.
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
                    Some(self.solve_monotone(l.p, r.p, guess, rising))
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

/// `p = tan(alpha / 2)` for `cos alpha = k`.
#[inline]
fn p_of_cos(k: f64) -> f64 {
    libm::sqrt((1.0 - k) / (1.0 + k))
}

/// `p = tan(alpha / 2)` for `sin alpha = k`.
#[inline]
fn p_of_sin(k: f64) -> f64 {
    k / (1.0 + libm::sqrt((1.0 - k * k).max(0.0)))
}

/// Finds `p = tan(alpha / 2)` for the split angle where both axes take the same time, the
/// fastest such one (see the module docs).
fn find_p(s0: DVec2, v0: DVec2, s1: DVec2, vmax: f64, amax: f64) -> f64 {
    let x = Axis::new(s0.x, v0.x, s1.x);
    let y = Axis::new(s0.y, v0.y, s1.y);
    if x.at_rest_on_target() {
        return if y.at_rest_on_target() { 0.0 } else { 1.0 };
    }
    if y.at_rest_on_target() {
        return 0.0;
    }
    let sync = Sync { x, y, vmax, amax };
    // First guess: exact for rest to rest, tan alpha = |dy'| / |dx'|, with the braking
    // distance added to the displacement.
    let half = 0.5 / amax;
    let gx = (x.d + x.u * x.u.abs() * half).abs();
    let gy = (y.d + y.u * y.u.abs() * half).abs();
    let len = libm::sqrt(gx * gx + gy * gy);
    let guess = if len > 0.0 { gy / (len + gx) } else { 0.5 };

    let x_dip = dip(&x, vmax, amax).map(|(k_c, k_m)| (p_of_cos(k_m), p_of_cos(k_c)));
    let y_dip = dip(&y, vmax, amax).map(|(k_c, k_m)| (p_of_sin(k_c), p_of_sin(k_m)));
    // Try to exclude the dips: on [x0, 1] the x time is at least 2 d / u (uniform braking
    // onto the target, its minimum there) and the y time at most its value at x0; likewise
    // on [0, y1] for y.
    let mut lo = 0.0;
    let mut hi = 1.0;
    // The bounds need the y dip left of the x dip (always so when |v0| <= vmax).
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
    if excluded {
        if let Some((_, y1)) = y_dip {
            if 2.0 * y.d / y.u > sync.tx_at(y1) {
                lo = y1;
            } else {
                excluded = false;
            }
        }
    }
    if excluded && lo < hi {
        // f rises on [lo, hi], f(lo) < 0 < f(hi): the only root.
        return sync.solve_monotone(lo, hi, guess, true).p;
    }
    // General case: search every monotone piece.
    let mut bounds = [0.0, 1.0, 1.0, 1.0, 1.0, 1.0];
    let mut n = 1;
    for (a, b) in [x_dip, y_dip].into_iter().flatten() {
        bounds[n] = a;
        bounds[n + 1] = b;
        n += 2;
    }
    bounds[n] = 1.0;
    n += 1;
    let bounds = &mut bounds[..n];
    bounds.sort_unstable_by(f64::total_cmp);
    sync.search_pieces(bounds, x_dip, y_dip, guess).p
}

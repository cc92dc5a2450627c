//! Two-dimensional synchronized bang-bang trajectory (Purwin & D'Andrea 2005).
//!
//! # Method
//!
//! Following Purwin and D'Andrea ("Trajectory generation and control for four wheeled
//! omnidirectional vehicles", Robotics and Autonomous Systems 54(1), 2006; presented 2005;
//! the design paper's reference \[6\]), the limits are split between the axes by an angle
//! `alpha`: the x axis gets the share `cos alpha` of `vmax` and `amax`, the y axis
//! `sin alpha`, and `alpha` is chosen so that both 1D trajectories take the same time. Their
//! implementation bisects on `alpha`; this one finds it with a safeguarded Newton iteration.
//!
//! **Axis times in closed form.** `T(k)`, the time of one axis under the share `k` of the
//! limits, and its derivative `dT/dk` are closed forms per case (moving away, overshoot,
//! braking from above its share of `vmax`, triangle, trapezoid; [`Axis::time_and_slope`]),
//! without building the trajectory.
//!
//! **Variable and function.** The search runs on `z = ln tan alpha` with
//! `g = 2 (T_x - T_y) / (T_x + T_y)`, which is `2 tanh(ln(T_x / T_y) / 2)`. For the long
//! trapezoid (`T ~ d / (k vmax)`) and the triangle from rest (`T ~ sqrt(d / k)`)
//! `ln(T_x / T_y)` is linear in `z`, so Newton on `g` converges fast from far away (on
//! `2 tanh(e / 2)` one step leaves an error of about `e^3 / 6`). The shares come from
//! `tan alpha` with one square root and no trigonometry; the step `exp(dz)` is the fourth
//! power of a (2, 2) Pade approximant, fused with the Newton quotient into one division.
//! A step that leaves the sign bracket, or follows a step that did not halve `|T_x - T_y|`,
//! is replaced by a bisection (geometric in `tan alpha`).
//!
//! **First guess.** `tan alpha = a_y / a_x` with `a = d / vmax - u / amax` (`d` the
//! distance to the target and `u` the start velocity towards it), which synchronizes the
//! long trapezoid `T ~ vmax/amax + a/k`, and is exact for rest to rest; then two Newton
//! steps on that model with the trapezoid's `u^2 / (2 amax vmax k^2)` term included. On
//! random field requests (12 x 9 m, start speed up to 3 m/s) the search then needs 2.9
//! evaluations of the two axis times on average (median 2; 37% need one).
//!
//! **Stopping.** Once `|T_x - T_y| <= 3e-4 s` the next Newton step is taken without
//! evaluating it (the iteration is quadratic with a small constant there, so it lands near
//! 1e-9 s); the two 1D trajectories built at the result verify it. If they differ by more
//! than 1e-7 s, the verified search below (which stops at 1e-9 s) redoes the split.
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
//!
//! **Degenerate cases** are exact: an axis at rest on its target gets no share (`alpha` is
//! 0 or pi/2) and the other axis the full limits. An axis whose required share is below
//! `1e-12` is treated the same way (it arrives early, by a negligible margin of time).
//!
//! **Validation.** The property tests compare against a plain 60-step bisection on `alpha`
//! (never slower by more than 1e-6 s) and check the synchronization error (at most 1e-6 s;
//! by construction at most 1e-7 s).

use crate::one_d::{Axis, InvLimits, Traj1d};
use crate::{check_finite, Limits, TrajError, MAX_MAGNITUDE, OVERSPEED_CLAMP};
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
    /// `tan alpha`, in `[0, inf]`.
    tan: f64,
}

impl Traj2d {
    /// The synchronized trajectory from `s0` (m) with velocity `v0` (m/s) to rest at `s1` (m).
    /// An initial speed above `vmax` by less than [`OVERSPEED_CLAMP`] is scaled down to
    /// `vmax`.
    ///
    /// Errors: an input NaN, infinite or beyond [`crate::MAX_MAGNITUDE`], or invalid limits.
    pub fn new(s0: DVec2, v0: DVec2, s1: DVec2, limits: Limits) -> Result<Self, TrajError> {
        check_inputs(s0, v0, s1, limits)?;
        let v0 = clamp_overspeed_2d(v0, limits.vmax);
        // Built in place in the result (no copy of the 280-byte trajectory).
        let mut out = Ok(Self::EMPTY);
        if let Ok(t) = &mut out {
            t.generate_into(s0, v0, s1, limits.vmax, limits.amax);
            if let Err(e) = t.check() {
                out = Err(e);
            }
        }
        out
    }

    /// A placeholder to generate into.
    pub(crate) const EMPTY: Traj2d = Traj2d {
        x: Traj1d::EMPTY,
        y: Traj1d::EMPTY,
        tan: 0.0,
    };

    /// Generation without checks or clamping (finite inputs, limits > 0), into `self`.
    #[inline(always)]
    pub(crate) fn generate_into(&mut self, s0: DVec2, v0: DVec2, s1: DVec2, vmax: f64, amax: f64) {
        let x = Axis::new(s0.x, v0.x, s1.x);
        let y = Axis::new(s0.y, v0.y, s1.y);
        let tan = fast_tan(&x, &y, vmax, amax);
        self.build_verified(tan, s0, v0, s1, vmax, amax);
    }

    /// Builds both axes for the fast search's `tan` (from [`fast_tan`] or its batched
    /// twin), verifies the synchronization and that the root is the fastest, and redoes the
    /// split with the verified search where either check fails.
    #[inline(always)]
    pub(crate) fn build_verified(
        &mut self,
        tan: f64,
        s0: DVec2,
        v0: DVec2,
        s1: DVec2,
        vmax: f64,
        amax: f64,
    ) {
        let t = self;
        t.tan = tan;
        let (c, s) = t.build(s0, v0, s1, vmax, amax);
        if t.tan > 0.0 && t.tan < f64::INFINITY {
            // The fast search takes its last Newton step unverified and assumes a single
            // root; the axes just built verify both. (Degenerate splits, 0 or inf, are exact
            // or unsynchronizable by design.)
            let x = Axis::new(s0.x, v0.x, s1.x);
            let y = Axis::new(s0.y, v0.y, s1.y);
            let (tx, ty) = (t.x.total_time(), t.y.total_time());
            let err = (tx - ty).abs();
            let synced = err <= SYNC_CHECK;
            if !(synced && only_root(&x, &y, c, s, tx.max(ty) + SYNC_CHECK, vmax, amax)) {
                // A synchronized result is a root: the search below only has to beat it.
                let known = synced.then_some(Eval {
                    tan: t.tan,
                    tx,
                    ty,
                    nz: f64::NAN,
                    nd: f64::NAN,
                });
                let tan = find_tan(s0, v0, s1, vmax, amax, false, known);
                if tan != t.tan {
                    t.tan = tan;
                    t.build(s0, v0, s1, vmax, amax);
                }
            }
        }
    }

    /// Generates both axes for `self.tan`; returns the shares `(cos, sin)` used.
    #[inline]
    fn build(&mut self, s0: DVec2, v0: DVec2, s1: DVec2, vmax: f64, amax: f64) -> (f64, f64) {
        let (c, s) = shares(self.tan);
        self.x.generate_into(s0.x, v0.x, s1.x, vmax * c, amax * c);
        self.y.generate_into(s0.y, v0.y, s1.y, vmax * s, amax * s);
        (c, s)
    }

    #[inline]
    pub(crate) fn check(&self) -> Result<(), TrajError> {
        self.x.check()?;
        self.y.check()
    }

    /// Total duration (s): the later of the two axes.
    #[inline]
    pub fn total_time(&self) -> f64 {
        self.x.total_time().max(self.y.total_time())
    }

    /// The angle (rad, in [0, pi/2]) that splits the limits between the axes.
    #[inline]
    pub fn alpha(&self) -> f64 {
        libm::atan(self.tan)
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
    // Squared speeds first: no square root unless it clamps.
    let speed2 = v0.length_squared();
    let hi = vmax + OVERSPEED_CLAMP;
    if speed2 > vmax * vmax && speed2 < hi * hi {
        let speed = libm::sqrt(speed2);
        if speed > vmax && speed < hi {
            return v0 * (vmax / speed);
        }
    }
    v0
}

/// The input checks of [`Traj2d::new`]: every coordinate finite and within
/// [`MAX_MAGNITUDE`], valid limits.
#[inline]
pub(crate) fn check_inputs(
    s0: DVec2,
    v0: DVec2,
    s1: DVec2,
    limits: Limits,
) -> Result<(), TrajError> {
    // One branch for the common case (NaN fails every comparison); the checks in order
    // only to name the first bad value.
    let m = MAX_MAGNITUDE;
    let ok = (s0.x.abs() <= m)
        & (s0.y.abs() <= m)
        & (v0.x.abs() <= m)
        & (v0.y.abs() <= m)
        & (s1.x.abs() <= m)
        & (s1.y.abs() <= m);
    if !ok {
        check_finite("s0.x", s0.x)?;
        check_finite("s0.y", s0.y)?;
        check_finite("v0.x", v0.x)?;
        check_finite("v0.y", v0.y)?;
        check_finite("s1.x", s1.x)?;
        check_finite("s1.y", s1.y)?;
    }
    limits.validate()
}

/// Smallest share of the limits an axis gets (keeps the 1D limits > 0).
const MIN_SHARE: f64 = 1e-12;
const MAX_INV_SHARE: f64 = 1.0 / MIN_SHARE;
/// The root finder stops once the axis times differ by at most this (s).
const SYNC_TOL: f64 = 1e-9;
/// The fast search takes a last Newton step without evaluating it once the axis times
/// differ by at most this (s): the iteration is quadratic with a constant below 1 here, so
/// the step lands within about 1e-9 s.
const SYNC_ACCEPT: f64 = 3e-4;
/// A fast result is redone by the verified search when the built axes differ by more than
/// this (s).
const SYNC_CHECK: f64 = 1e-7;
/// Newton steps on the trapezoid model for the first guess (see [`first_guess`]).
const GUESS_ITERATIONS: usize = 2;
/// Search range of `tan alpha`; beyond it both shares are clamped by [`MIN_SHARE`] anyway.
const TAN_MIN: f64 = 1e-13;
const TAN_MAX: f64 = 1e13;
/// The bracket in `tan alpha` is never narrowed below this relative width.
const TAN_REL: f64 = 1e-15;
/// Evaluations of the time difference per root search, at most.
const MAX_ITER: usize = 100;

/// The shares `(cos alpha, sin alpha)` of the limits for `tan alpha` in `[0, inf]`, each at
/// least [`MIN_SHARE`].
#[inline]
pub(crate) fn shares(tan: f64) -> (f64, f64) {
    let (c, s) = shares_raw(tan);
    (c.max(MIN_SHARE), s.max(MIN_SHARE))
}

/// `(cos alpha, sin alpha)` for `tan alpha` in `[0, inf]`, without overflow.
#[inline]
fn shares_raw(tan: f64) -> (f64, f64) {
    let (c, s, _, _) = shares_and_inverses(tan);
    (c, s)
}

/// `(cos, sin, 1 / max(cos, MIN_SHARE), 1 / max(sin, MIN_SHARE))` for `tan alpha` in
/// `[0, inf]`: two divisions and a square root.
#[inline]
fn shares_and_inverses(tan: f64) -> (f64, f64, f64, f64) {
    const MAX_INV: f64 = 1.0 / MIN_SHARE;
    if tan <= 1.0 {
        let r = libm::sqrt(1.0 + tan * tan);
        let c = 1.0 / r;
        (c, tan * c, r, (r / tan).min(MAX_INV))
    } else {
        let cot = 1.0 / tan;
        let r = libm::sqrt(1.0 + cot * cot);
        let s = 1.0 / r;
        (cot * s, s, (r * tan).min(MAX_INV), r)
    }
}

/// One evaluation of both axis times at `tan alpha`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Eval {
    tan: f64,
    tx: f64,
    ty: f64,
    /// The Newton step in `z = ln tan alpha` on `g = 2 (tx - ty) / (tx + ty)` (that is
    /// `2 tanh(ln(tx / ty) / 2)`, nearly linear in `z`) is `dz = -g / (dg/dz) = nz / nd`.
    nz: f64,
    nd: f64,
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
#[derive(Clone, Copy)]
pub(crate) struct Synchronization {
    pub x: Axis,
    pub y: Axis,
    pub l: InvLimits,
}

impl Synchronization {
    #[inline(always)]
    pub(crate) fn eval(&self, tan: f64) -> Eval {
        // r = sqrt(1 + tan^2) = 1 / cos; the divisions do not wait for the square root.
        let t2 = 1.0 + tan * tan;
        let r = libm::sqrt(t2);
        let w = 1.0 / t2;
        let inv_tan = 1.0 / tan;
        let c = r * w;
        let s = tan * c;
        let (inv_c, inv_s) = (r.min(MAX_INV_SHARE), (r * inv_tan).min(MAX_INV_SHARE));
        let (tx, dtx) = self.x.time_and_slope(c.max(MIN_SHARE), inv_c, &self.l);
        let (ty, dty) = self.y.time_and_slope(s.max(MIN_SHARE), inv_s, &self.l);
        // dc/dz = -s^2 c and ds/dz = s c^2 for z = ln tan alpha.
        let dcz = if c > MIN_SHARE { -s * s * c } else { 0.0 };
        let dsz = if s > MIN_SHARE { s * c * c } else { 0.0 };
        let (dtx, dty) = (dtx * dcz, dty * dsz);
        // g = 2 (tx - ty) / (tx + ty), dg/dz = 4 (dtx ty - tx dty) / (tx + ty)^2.
        Eval {
            tan,
            tx,
            ty,
            nz: -(tx - ty) * (tx + ty),
            nd: 2.0 * (dtx * ty - tx * dty),
        }
    }

    #[inline]
    fn tx_at(&self, tan: f64) -> f64 {
        let (c, _, inv_c, _) = shares_and_inverses(tan);
        self.x.time_and_slope(c.max(MIN_SHARE), inv_c, &self.l).0
    }

    #[inline]
    fn ty_at(&self, tan: f64) -> f64 {
        let (_, s, _, inv_s) = shares_and_inverses(tan);
        self.y.time_and_slope(s.max(MIN_SHARE), inv_s, &self.l).0
    }

    /// [`Synchronization::solve_monotone`] over `[TAN_MIN, TAN_MAX]`, rising, with `fast`, returning
    /// only `tan`: the same iterates and the same result, without the bookkeeping of full
    /// evaluations that the verified search needs.
    #[inline(always)]
    fn solve_fast(&self, guess: f64) -> f64 {
        let mut search = FastSearch::new(guess);
        loop {
            if let Some(tan) = search.step(&self.eval(search.tan)) {
                return tan;
            }
        }
    }

    /// The root of the time difference for `tan alpha` in `[lo, hi]`, where it is monotone
    /// (`rising`: increasing) and its signs at `lo` and `hi` bracket a root (assumed, not
    /// evaluated). Safeguarded Newton on `g` ([`Eval::nz`], [`Eval::nd`]) over `ln tan alpha`; bisection
    /// (geometric in `tan alpha`) when a step leaves the bracket or the previous step did
    /// not halve the time difference. Returns the best evaluation seen; with `fast`, it may
    /// return an unverified last Newton step instead (only its `tan` is meaningful then).
    fn solve_monotone(
        &self,
        mut lo: f64,
        mut hi: f64,
        guess: f64,
        rising: bool,
        fast: bool,
    ) -> Eval {
        let sign = if rising { 1.0 } else { -1.0 };
        let mut tan = if guess > lo && guess < hi {
            guess
        } else {
            libm::sqrt(lo * hi)
        };
        let mut best: Option<Eval> = None;
        let mut f_old = f64::INFINITY;
        for _ in 0..MAX_ITER {
            let e = self.eval(tan);
            let f = sign * e.f();
            if best.is_none_or(|b| f.abs() < b.f().abs()) {
                best = Some(e);
            }
            if f.abs() <= SYNC_TOL {
                return e;
            }
            if f < 0.0 {
                lo = tan;
            } else {
                hi = tan;
            }
            if hi - lo <= TAN_REL * hi {
                break;
            }
            let newton = tan * exp_step(e.nz, e.nd);
            let newton_ok = newton > lo && newton < hi && f.abs() <= 0.5 * f_old;
            if fast && newton_ok && f.abs() <= SYNC_ACCEPT {
                return Eval {
                    tan: newton,
                    tx: f64::NAN,
                    ty: f64::NAN,
                    nz: f64::NAN,
                    nd: f64::NAN,
                };
            }
            let next = if newton_ok {
                newton
            } else {
                libm::sqrt(lo * hi)
            };
            f_old = f.abs();
            tan = next;
        }
        // best is always set: the loop runs at least once.
        best.unwrap_or_else(|| self.eval(tan))
    }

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
            let m = self.eval(libm::sqrt(l.tan * r.tan));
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
            let mid = libm::sqrt(l.tan * r.tan);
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

/// The state of the fast search ([`Sync::solve_fast`]) between two evaluations, so that
/// [`Traj2d::new_batch`] can run several searches in lockstep with the same iterates.
#[derive(Debug, Clone, Copy)]
pub(crate) struct FastSearch {
    /// The next `tan alpha` to evaluate.
    pub tan: f64,
    lo: f64,
    hi: f64,
    /// The evaluation with the smallest |f| so far (the first one to begin with).
    best_f: f64,
    best_tan: f64,
    f_old: f64,
    evals: usize,
}

impl FastSearch {
    /// Starts at `guess`, or the geometric middle of `[TAN_MIN, TAN_MAX]` outside it.
    #[inline(always)]
    pub(crate) fn new(guess: f64) -> Self {
        let (lo, hi) = (TAN_MIN, TAN_MAX);
        let tan = if guess > lo && guess < hi {
            guess
        } else {
            libm::sqrt(lo * hi)
        };
        FastSearch {
            tan,
            lo,
            hi,
            best_f: f64::INFINITY,
            best_tan: tan,
            f_old: f64::INFINITY,
            evals: 0,
        }
    }

    /// Takes the evaluation `e` at `self.tan`: the result once the search stops, else
    /// `None` with the next `tan` to evaluate. Stops after [`MAX_ITER`] evaluations at the
    /// latest.
    #[inline(always)]
    pub(crate) fn step(&mut self, e: &Eval) -> Option<f64> {
        let tan = self.tan;
        let f = e.f();
        let f_abs = f.abs();
        if self.evals == 0 || f_abs < self.best_f {
            self.best_f = f_abs;
            self.best_tan = tan;
        }
        if f_abs <= SYNC_TOL {
            return Some(tan);
        }
        if f < 0.0 {
            self.lo = tan;
        } else {
            self.hi = tan;
        }
        let (lo, hi) = (self.lo, self.hi);
        if hi - lo <= TAN_REL * hi {
            return Some(self.best_tan);
        }
        let newton = tan * exp_step(e.nz, e.nd);
        let newton_ok = newton > lo && newton < hi && f_abs <= 0.5 * self.f_old;
        if newton_ok && f_abs <= SYNC_ACCEPT {
            return Some(newton);
        }
        self.f_old = f_abs;
        self.tan = if newton_ok {
            newton
        } else {
            libm::sqrt(lo * hi)
        };
        self.evals += 1;
        (self.evals >= MAX_ITER).then_some(self.best_tan)
    }
}

/// `exp(dz)` for a Newton step `dz = nz / nd` in `ln tan alpha`: the fourth power of the
/// (2, 2) Pade approximant at `dz / 4` (relative error about 1e-7 dz^5, so the iteration
/// stays quadratic near the root), positive and increasing for `dz` clamped to [-12, 12].
/// One division: with `x = dz / 4`, `(1 + x/2 + x^2/12) / (1 - x/2 + x^2/12)` times
/// `192 nd^2` is `(192 nd^2 + 24 nz nd + nz^2) / (192 nd^2 - 24 nz nd + nz^2)`. NaN when
/// `nd` is 0 or NaN (the caller then bisects).
#[inline]
fn exp_step(nz: f64, nd: f64) -> f64 {
    let (nz, nd) = if nd < 0.0 { (-nz, -nd) } else { (nz, nd) };
    let lim = 12.0 * nd;
    // Not f64::clamp: it panics on a NaN bound.
    let nz = if nz > lim {
        lim
    } else if nz < -lim {
        -lim
    } else {
        nz
    };
    let d2 = 192.0 * nd * nd + nz * nz;
    let cross = 24.0 * nz * nd;
    let p = (d2 + cross) / (d2 - cross);
    let p2 = p * p;
    p2 * p2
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
    (libm::sqrt((1.0 - k * k).max(0.0)) / k).clamp(TAN_MIN, TAN_MAX)
}

/// `tan alpha` for `sin alpha = k` in (0, 1].
#[inline]
fn tan_of_sin(k: f64) -> f64 {
    (k / libm::sqrt((1.0 - k * k).max(0.0))).clamp(TAN_MIN, TAN_MAX)
}

/// The first guess: `tan alpha = a_y / a_x` with `a = d / vmax - u / amax`, the
/// synchronization of `T ~ a / k`, which is the time of a long trapezoid (the `u^2 / k^2`
/// term neglected) and exact for rest to rest, refined by Newton steps on the model with
/// that term; else from the distances including braking.
#[inline]
pub(crate) fn first_guess(x: &Axis, y: &Axis, l: &InvLimits) -> f64 {
    let (ax, ay) = (
        x.d * l.inv_vmax - x.u * l.inv_amax,
        y.d * l.inv_vmax - y.u * l.inv_amax,
    );
    if ax > 0.0 && ay > 0.0 {
        // Newton steps on the long-trapezoid model including its u^2 terms,
        // T ~ vmax/amax + a/k + b/k^2 with b = u^2 / (2 amax vmax): with r = sqrt(1 + t^2)
        // (1/cos = r, 1/sin = r/t) the synchronization a_x/cos + b_x/cos^2 = a_y/sin +
        // b_y/sin^2 is h(t) = a_x t^2 + r (b_x t^2 - b_y) - a_y t = 0.
        let b = 0.5 * l.inv_amax * l.inv_vmax;
        let (bx, by) = (b * x.u * x.u, b * y.u * y.u);
        let mut t = ay / ax;
        for _ in 0..GUESS_ITERATIONS {
            let t2 = 1.0 + t * t;
            let r = libm::sqrt(t2);
            // 1 / r as r / (1 + t^2): the division does not wait for the square root.
            let inv_r = r * (1.0 / t2);
            let w = bx * t * t - by;
            let h = ax * t * t + r * w - ay * t;
            let dh = 2.0 * ax * t + t * inv_r * w + 2.0 * r * bx * t - ay;
            let next = t - h / dh;
            // The model root is positive; a wild step keeps the previous value.
            if next > 0.0 {
                t = next;
            }
        }
        t
    } else {
        let half = 0.5 * l.inv_amax;
        (y.d + y.u * y.u * half) / (x.d + x.u * x.u * half)
    }
    .clamp(TAN_MIN, TAN_MAX)
}

/// The fast search: one safeguarded Newton run over the whole range, the last step
/// unverified. Its result is checked by [`only_root`] once the axes are built.
#[inline]
fn fast_tan(x: &Axis, y: &Axis, vmax: f64, amax: f64) -> f64 {
    if x.at_rest_on_target() {
        return if y.at_rest_on_target() {
            0.0
        } else {
            f64::INFINITY
        };
    }
    if y.at_rest_on_target() {
        return 0.0;
    }
    let sync = Synchronization {
        x: *x,
        y: *y,
        l: InvLimits::new(vmax, amax),
    };
    let guess = first_guess(x, y, &sync.l);
    sync.solve_fast(guess)
}

/// Where a root's share `k` of one axis lies relative to that axis's dip (module docs).
enum DipSide {
    /// No dip: the axis time is monotone in its share.
    None,
    /// Share below the dip (`k < k_c`).
    Below,
    /// Share above the dip (`k > k_m`); the axis takes at least `2 d / u` at every share
    /// from the dip down, so with `2 d / u > T` no root there beats the one at time `T`.
    Above { clear: bool },
    /// Inside the dip.
    Inside,
}

/// Division-free classification for the share `k` of axis `a` at a root of time `t`.
#[inline]
fn dip_side(a: &Axis, k: f64, t: f64, vmax: f64, amax: f64) -> DipSide {
    let u2 = a.u * a.u;
    let ad = amax * a.d;
    // Dip exists: u > 0, d amax > u vmax and k_c = u^2 / (2 amax d) < 1.
    if !(a.u > 0.0 && ad > a.u * vmax && u2 < 2.0 * ad) {
        DipSide::None
    } else if k * 2.0 * ad < u2 {
        DipSide::Below
    } else if k * (a.u * vmax + ad) > u2 {
        DipSide::Above {
            clear: 2.0 * a.d > t * a.u,
        }
    } else {
        DipSide::Inside
    }
}

/// True when the root with shares `(c, s)` and total time `t` (an upper bound) is provably
/// the fastest root (see the module docs): the x time increases and the y time decreases
/// with alpha except inside their dips, so
/// * without dips the root is the only one;
/// * with one dip, a root past it (share below) is the only one on its monotone side and
///   the others are slower; a root before it (share above) is the only one when the dip
///   side is cleared by the `2 d / u` bound;
/// * with both dips, a root between them (both shares above) when both bounds clear.
#[inline]
fn only_root(x: &Axis, y: &Axis, c: f64, s: f64, t: f64, vmax: f64, amax: f64) -> bool {
    use DipSide::*;
    match (dip_side(x, c, t, vmax, amax), dip_side(y, s, t, vmax, amax)) {
        (None, None) => true,
        (Below, None) | (None, Below) => true,
        (Above { clear }, None) | (None, Above { clear }) => clear,
        (Above { clear: cx }, Above { clear: cy }) => cx && cy,
        _ => false,
    }
}

/// Finds `tan alpha` for the split angle where both axes take the same time, the fastest
/// such one (see the module docs). The verified path behind [`fast_tan`].
/// With `fast`, the last Newton step is not verified (see [`SYNC_ACCEPT`]); `known` is a
/// root found before, to beat.
fn find_tan(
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
    if x.at_rest_on_target() {
        return if y.at_rest_on_target() {
            0.0
        } else {
            f64::INFINITY
        };
    }
    if y.at_rest_on_target() {
        return 0.0;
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

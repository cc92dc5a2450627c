//! The fast search for the split angle of a [`Traj2d`](super::Traj2d).
//!
//! **Axis times in closed form.** `T(k)`, the time of one axis under the share `k` of the
//! limits, and its derivative `dT/dk` are closed forms per case (moving away, overshoot,
//! braking from above its share of `vmax`, triangle, trapezoid; [`Axis::time_and_slope`](crate::one_d::Axis::time_and_slope)),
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
//! random field requests (12 x 9 m, start speed up to 3 m/s; the workload of `sslplan bench
//! traj`) the search then needs 2.5 evaluations of the two axis times on average (median 2;
//! 37% need one, 31% two, 16% three, 7% six or more; pinned by a test below).
//!
//! **Stopping.** Once `|T_x - T_y| <= 3e-4 s` the next Newton step is taken without
//! evaluating it (the iteration is quadratic with a small constant there, so it lands near
//! 1e-9 s); the two 1D trajectories built at the result verify it. If they differ by more
//! than 1e-7 s, the verified search (`roots.rs`, stopping at 1e-9 s) redoes the split.

use crate::one_d::{Axis, InvLimits};

/// Smallest share of the limits an axis gets (keeps the 1D limits > 0).
pub(super) const MIN_SHARE: f64 = 1e-12;
pub(super) const MAX_INV_SHARE: f64 = 1.0 / MIN_SHARE;
/// The root finder stops once the axis times differ by at most this (s).
pub(super) const SYNC_TOL: f64 = 1e-9;
/// The fast search takes a last Newton step without evaluating it once the axis times
/// differ by at most this (s): the iteration is quadratic with a constant below 1 here, so
/// the step lands within about 1e-9 s.
pub(super) const SYNC_ACCEPT: f64 = 3e-4;
/// A fast result is redone by the verified search when the built axes differ by more than
/// this (s).
pub(super) const SYNC_CHECK: f64 = 1e-7;
/// Newton steps on the trapezoid model for the first guess (see [`first_guess`]).
pub(super) const GUESS_ITERATIONS: usize = 2;
/// Search range of `tan alpha`; beyond it both shares are clamped by [`MIN_SHARE`] anyway.
pub(super) const TAN_MIN: f64 = 1e-13;
pub(super) const TAN_MAX: f64 = 1e13;
/// The bracket in `tan alpha` is never narrowed below this relative width.
pub(super) const TAN_REL: f64 = 1e-15;
/// Evaluations of the time difference per root search, at most.
pub(super) const MAX_ITER: usize = 100;

/// The shares `(cos alpha, sin alpha)` of the limits for `tan alpha` in `[0, inf]`, each at
/// least [`MIN_SHARE`].
#[inline]
pub(crate) fn shares(tan: f64) -> (f64, f64) {
    let (c, s) = shares_raw(tan);
    (c.max(MIN_SHARE), s.max(MIN_SHARE))
}

/// `(cos alpha, sin alpha)` for `tan alpha` in `[0, inf]`, without overflow.
#[inline]
pub(super) fn shares_raw(tan: f64) -> (f64, f64) {
    let (c, s, _, _) = shares_and_inverses(tan);
    (c, s)
}

/// `(cos, sin, 1 / max(cos, MIN_SHARE), 1 / max(sin, MIN_SHARE))` for `tan alpha` in
/// `[0, inf]`: two divisions and a square root.
#[inline]
pub(super) fn shares_and_inverses(tan: f64) -> (f64, f64, f64, f64) {
    const MAX_INV: f64 = 1.0 / MIN_SHARE;
    if tan <= 1.0 {
        let r = crate::sqrt(1.0 + tan * tan);
        let c = 1.0 / r;
        (c, tan * c, r, (r / tan).min(MAX_INV))
    } else {
        let cot = 1.0 / tan;
        let r = crate::sqrt(1.0 + cot * cot);
        let s = 1.0 / r;
        (cot * s, s, (r * tan).min(MAX_INV), r)
    }
}

/// One evaluation of both axis times at `tan alpha`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Eval {
    pub(super) tan: f64,
    pub(super) tx: f64,
    pub(super) ty: f64,
    /// The Newton step in `z = ln tan alpha` on `g = 2 (tx - ty) / (tx + ty)` (that is
    /// `2 tanh(ln(tx / ty) / 2)`, nearly linear in `z`) is `dz = -g / (dg/dz) = nz / nd`.
    pub(super) nz: f64,
    pub(super) nd: f64,
}

impl Eval {
    #[inline]
    pub(super) fn f(&self) -> f64 {
        self.tx - self.ty
    }

    #[inline]
    pub(super) fn total(&self) -> f64 {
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
        self.eval_with::<false>(tan)
    }

    /// [`Synchronization::eval`] without branches (the same bits), for the batched search.
    #[inline(always)]
    pub(crate) fn eval_selected(&self, tan: f64) -> Eval {
        self.eval_with::<true>(tan)
    }

    /// Both axis times and the Newton step at `tan`; the axis times branch-free with
    /// `SELECTED`.
    #[inline(always)]
    fn eval_with<const SELECTED: bool>(&self, tan: f64) -> Eval {
        let time_and_slope = if SELECTED {
            Axis::time_and_slope_selected
        } else {
            Axis::time_and_slope
        };
        // r = sqrt(1 + tan^2) = 1 / cos; the divisions do not wait for the square root.
        let t2 = 1.0 + tan * tan;
        let r = crate::sqrt(t2);
        let w = 1.0 / t2;
        let inv_tan = 1.0 / tan;
        let c = r * w;
        let s = tan * c;
        let (inv_c, inv_s) = (r.min(MAX_INV_SHARE), (r * inv_tan).min(MAX_INV_SHARE));
        let (tx, dtx) = time_and_slope(&self.x, c.max(MIN_SHARE), inv_c, &self.l);
        let (ty, dty) = time_and_slope(&self.y, s.max(MIN_SHARE), inv_s, &self.l);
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
    pub(super) fn tx_at(&self, tan: f64) -> f64 {
        let (c, _, inv_c, _) = shares_and_inverses(tan);
        self.x.time_and_slope(c.max(MIN_SHARE), inv_c, &self.l).0
    }

    #[inline]
    pub(super) fn ty_at(&self, tan: f64) -> f64 {
        let (_, s, _, inv_s) = shares_and_inverses(tan);
        self.y.time_and_slope(s.max(MIN_SHARE), inv_s, &self.l).0
    }

    /// [`Synchronization::solve_monotone`] over `[TAN_MIN, TAN_MAX]`, rising, with `fast`, returning
    /// only `tan`: the same iterates and the same result, without the bookkeeping of full
    /// evaluations that the verified search needs.
    #[inline(always)]
    pub(super) fn solve_fast(&self, guess: f64) -> f64 {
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
    pub(super) fn solve_monotone(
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
            crate::sqrt(lo * hi)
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
                crate::sqrt(lo * hi)
            };
            f_old = f.abs();
            tan = next;
        }
        // best is always set: the loop runs at least once.
        best.unwrap_or_else(|| self.eval(tan))
    }
}

/// The state of the fast search ([`Synchronization::solve_fast`]) between two evaluations, so that
/// [`Traj2d::new_batch`](crate::Traj2d::new_batch) can run several searches in lockstep with the same iterates.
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
    /// Evaluations so far (a whole number; a float so that the batched lanes keep it in
    /// the same vector registers as the rest).
    evals: f64,
}

impl FastSearch {
    /// Starts at `guess`, or the geometric middle of `[TAN_MIN, TAN_MAX]` outside it.
    #[inline(always)]
    pub(crate) fn new(guess: f64) -> Self {
        let (lo, hi) = (TAN_MIN, TAN_MAX);
        let tan = if guess > lo && guess < hi {
            guess
        } else {
            crate::sqrt(lo * hi)
        };
        FastSearch {
            tan,
            lo,
            hi,
            best_f: f64::INFINITY,
            best_tan: tan,
            f_old: f64::INFINITY,
            evals: 0.0,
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
        if self.evals == 0.0 || f_abs < self.best_f {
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
            crate::sqrt(lo * hi)
        };
        self.evals += 1.0;
        (self.evals >= MAX_ITER as f64).then_some(self.best_tan)
    }

    /// [`FastSearch::step`] without branches, the same iterates and result: returns
    /// whether the search stops and its result then (else the state holds the next `tan`).
    /// For the batched search's lanes, which run side by side.
    #[inline(always)]
    pub(crate) fn step_selected(&mut self, e: &Eval) -> (bool, f64) {
        use crate::select;
        let tan = self.tan;
        let f = e.f();
        let f_abs = f.abs();
        let better = (self.evals == 0.0) | (f_abs < self.best_f);
        self.best_f = select(better, f_abs, self.best_f);
        self.best_tan = select(better, tan, self.best_tan);
        let synced = f_abs <= SYNC_TOL;
        let below = f < 0.0;
        self.lo = select(below, tan, self.lo);
        self.hi = select(below, self.hi, tan);
        let (lo, hi) = (self.lo, self.hi);
        let narrow = hi - lo <= TAN_REL * hi;
        let newton = tan * exp_step_selected(e.nz, e.nd);
        let newton_ok = (newton > lo) & (newton < hi) & (f_abs <= 0.5 * self.f_old);
        let accept = newton_ok & (f_abs <= SYNC_ACCEPT);
        self.f_old = f_abs;
        let bisect = crate::sqrt(lo * hi);
        self.tan = select(newton_ok, newton, bisect);
        self.evals += 1.0;
        let result = select(synced, tan, select(narrow | !accept, self.best_tan, newton));
        (
            synced | narrow | accept | (self.evals >= MAX_ITER as f64),
            result,
        )
    }
}

/// The fast searches of [`LANES`] requests side by side for
/// [`Traj2d::new_batch`](crate::Traj2d::new_batch), as a structure of arrays (one array per
/// quantity, one entry per lane): each round is the same branch-free code for every lane
/// ([`Synchronization::eval_selected`], [`FastSearch::step_selected`]), which the compiler
/// runs in vector registers, two lanes per instruction.
#[derive(Clone, Copy)]
pub(crate) struct SearchLanes {
    xd: [f64; LANES],
    xu: [f64; LANES],
    yd: [f64; LANES],
    yu: [f64; LANES],
    vmax: [f64; LANES],
    amax: [f64; LANES],
    inv_vmax: [f64; LANES],
    inv_amax: [f64; LANES],
    tan: [f64; LANES],
    lo: [f64; LANES],
    hi: [f64; LANES],
    best_f: [f64; LANES],
    best_tan: [f64; LANES],
    f_old: [f64; LANES],
    evals: [f64; LANES],
}

/// Lanes of [`SearchLanes`].
pub(crate) const LANES: usize = 4;

impl SearchLanes {
    /// Every lane on the same harmless problem (both axes 1 m from rest, limits 1).
    pub(crate) fn new() -> Self {
        let sync = Synchronization {
            x: Axis { d: 1.0, u: 0.0 },
            y: Axis { d: 1.0, u: 0.0 },
            l: InvLimits::new(1.0, 1.0),
        };
        let search = FastSearch::new(1.0);
        let mut lanes = SearchLanes {
            xd: [0.0; LANES],
            xu: [0.0; LANES],
            yd: [0.0; LANES],
            yu: [0.0; LANES],
            vmax: [0.0; LANES],
            amax: [0.0; LANES],
            inv_vmax: [0.0; LANES],
            inv_amax: [0.0; LANES],
            tan: [0.0; LANES],
            lo: [0.0; LANES],
            hi: [0.0; LANES],
            best_f: [0.0; LANES],
            best_tan: [0.0; LANES],
            f_old: [0.0; LANES],
            evals: [0.0; LANES],
        };
        for i in 0..LANES {
            lanes.set(i, &sync, search);
        }
        lanes
    }

    /// Puts the problem `sync` with the search `search` into lane `i`.
    #[inline(always)]
    pub(crate) fn set(&mut self, i: usize, sync: &Synchronization, search: FastSearch) {
        self.xd[i] = sync.x.d;
        self.xu[i] = sync.x.u;
        self.yd[i] = sync.y.d;
        self.yu[i] = sync.y.u;
        self.vmax[i] = sync.l.vmax;
        self.amax[i] = sync.l.amax;
        self.inv_vmax[i] = sync.l.inv_vmax;
        self.inv_amax[i] = sync.l.inv_amax;
        self.tan[i] = search.tan;
        self.lo[i] = search.lo;
        self.hi[i] = search.hi;
        self.best_f[i] = search.best_f;
        self.best_tan[i] = search.best_tan;
        self.f_old[i] = search.f_old;
        self.evals[i] = search.evals;
    }

    /// One evaluation and step of every lane: `stops[i]` says whether lane `i`'s search
    /// stopped, with the result `tans[i]` (see [`FastSearch::step_selected`]).
    #[inline(always)]
    pub(crate) fn round(&mut self, stops: &mut [bool; LANES], tans: &mut [f64; LANES]) {
        for i in 0..LANES {
            let sync = Synchronization {
                x: Axis {
                    d: self.xd[i],
                    u: self.xu[i],
                },
                y: Axis {
                    d: self.yd[i],
                    u: self.yu[i],
                },
                l: InvLimits {
                    vmax: self.vmax[i],
                    amax: self.amax[i],
                    inv_vmax: self.inv_vmax[i],
                    inv_amax: self.inv_amax[i],
                },
            };
            let mut search = FastSearch {
                tan: self.tan[i],
                lo: self.lo[i],
                hi: self.hi[i],
                best_f: self.best_f[i],
                best_tan: self.best_tan[i],
                f_old: self.f_old[i],
                evals: self.evals[i],
            };
            let e = sync.eval_selected(search.tan);
            let (stop, tan) = search.step_selected(&e);
            self.tan[i] = search.tan;
            self.lo[i] = search.lo;
            self.hi[i] = search.hi;
            self.best_f[i] = search.best_f;
            self.best_tan[i] = search.best_tan;
            self.f_old[i] = search.f_old;
            self.evals[i] = search.evals;
            stops[i] = stop;
            tans[i] = tan;
        }
    }
}

/// `exp(dz)` for a Newton step `dz = nz / nd` in `ln tan alpha`: the fourth power of the
/// (2, 2) Pade approximant at `dz / 4` (relative error about 1e-7 dz^5, so the iteration
/// stays quadratic near the root), positive and increasing for `dz` clamped to [-12, 12].
/// One division: with `x = dz / 4`, `(1 + x/2 + x^2/12) / (1 - x/2 + x^2/12)` times
/// `192 nd^2` is `(192 nd^2 + 24 nz nd + nz^2) / (192 nd^2 - 24 nz nd + nz^2)`. NaN when
/// `nd` is 0 or NaN (the caller then bisects).
/// [`exp_step`] without branches, the same bits.
#[inline(always)]
fn exp_step_selected(nz: f64, nd: f64) -> f64 {
    use crate::select;
    let flip = nd < 0.0;
    let (nz, nd) = (select(flip, -nz, nz), select(flip, -nd, nd));
    let lim = 12.0 * nd;
    let nz = select(nz > lim, lim, select(nz < -lim, -lim, nz));
    let d2 = 192.0 * nd * nd + nz * nz;
    let cross = 24.0 * nz * nd;
    let p = (d2 + cross) / (d2 - cross);
    let p2 = p * p;
    p2 * p2
}

#[inline]
pub(super) fn exp_step(nz: f64, nd: f64) -> f64 {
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

/// The split when an axis already rests on its target, without a search: everything to
/// the other axis (tan 0 when y rests, infinite when only x rests, 0 when both rest).
#[inline(always)]
pub(super) fn at_rest_tan(x: &Axis, y: &Axis) -> Option<f64> {
    match (x.at_rest_on_target(), y.at_rest_on_target()) {
        (true, false) => Some(f64::INFINITY),
        (_, true) => Some(0.0),
        (false, false) => None,
    }
}

/// The fast search: one safeguarded Newton run over the whole range, the last step
/// unverified. Its result is checked by [`super::roots::only_root`] once the axes are built.
#[inline]
pub(super) fn fast_tan(x: &Axis, y: &Axis, vmax: f64, amax: f64) -> f64 {
    if let Some(tan) = at_rest_tan(x, y) {
        return tan;
    }
    let sync = Synchronization {
        x: *x,
        y: *y,
        l: InvLimits::new(vmax, amax),
    };
    let guess = first_guess(x, y, &sync.l);
    sync.solve_fast(guess)
}

mod guess;
pub(crate) use guess::{first_guess, first_guess_selected};

#[cfg(test)]
mod tests;

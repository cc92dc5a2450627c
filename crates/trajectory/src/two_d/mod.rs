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
//! The split search (axis times in closed form, the variable, the first guess, stopping)
//! is in `search.rs`; the choice among several roots in `roots.rs`.
//!
//! **Degenerate cases** are exact: an axis at rest on its target gets no share (`alpha` is
//! 0 or pi/2) and the other axis the full limits. An axis whose required share is below
//! `1e-12` is treated the same way (it arrives early, by a negligible margin of time).
//!
//! **Validation.** The property tests compare against a plain 60-step bisection on `alpha`
//! (never slower by more than 1e-6 s) and check the synchronization error (at most 1e-6 s;
//! by construction at most 1e-7 s).

mod roots;
mod search;

pub(crate) use search::{
    first_guess_selected, shares, Eval, FastSearch, SearchLanes, Synchronization, LANES,
};

use crate::one_d::{Axis, Traj1d};
use crate::{check_finite, Limits, TrajError, MAX_MAGNITUDE, OVERSPEED_CLAMP};
use glam::DVec2;
use roots::{find_tan, only_root};
use search::{fast_tan, SYNC_CHECK};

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

    /// Builds both axes for the fast search's `tan` (from [`search::fast_tan`] or its batched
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
        let speed = crate::sqrt(speed2);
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

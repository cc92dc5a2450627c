//! Orientation trajectory: 1D on the angle, the short way round.

use crate::{check_finite_any, Limits, State1d, Traj1d, TrajError};
use core::f64::consts::{PI, TAU};

/// Wraps an angle to (-pi, pi] (rad). Non-finite input gives NaN.
#[inline]
pub fn wrap_angle(a: f64) -> f64 {
    if a > -PI && a <= PI {
        return a;
    }
    // The IEEE remainder is exact: a - n TAU with the integer n nearest to a / TAU, in
    // [-pi, pi] (TAU / 2 == PI exactly in binary).
    let w = libm::remainder(a, TAU);
    if w <= -PI {
        w + TAU
    } else {
        w
    }
}

/// A 1D bang-bang trajectory on the orientation (rad, rad/s, rad/s^2), turning the short way
/// to the target. Angles it reports are wrapped to (-pi, pi].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrajOrientation {
    inner: Traj1d,
}

impl TrajOrientation {
    /// From orientation `s0` (rad) and angular velocity `v0` (rad/s) to rest at `s1` (rad),
    /// the short way round, with angular limits (rad/s, rad/s^2). The angles may be any
    /// finite number; `v0` is limited like a 1D velocity.
    ///
    /// ```
    /// use sslplan_trajectory::{Limits, TrajOrientation};
    /// // From 3 rad to -3 rad: 0.28 rad forwards through pi, not 6 rad backwards.
    /// let t = TrajOrientation::new(3.0, 0.0, -3.0, Limits::new(10.0, 20.0)?)?;
    /// assert!(t.velocity(0.5 * t.total_time()) > 0.0);
    /// assert!((t.position(t.total_time()) + 3.0).abs() < 1e-12);
    /// # Ok::<(), sslplan_trajectory::TrajError>(())
    /// ```
    pub fn new(s0: f64, v0: f64, s1: f64, limits: Limits) -> Result<Self, TrajError> {
        check_finite_any("s0", s0)?;
        check_finite_any("s1", s1)?;
        let start = wrap_angle(s0);
        let target = start + wrap_angle(s1 - start);
        Ok(TrajOrientation {
            inner: Traj1d::new(start, v0, target, limits)?,
        })
    }

    /// Total duration (s).
    #[inline]
    pub fn total_time(&self) -> f64 {
        self.inner.total_time()
    }

    /// The unwrapped 1D trajectory underneath (its positions may leave (-pi, pi]).
    #[inline]
    pub fn unwrapped(&self) -> &Traj1d {
        &self.inner
    }

    /// State at time `t` (s), with the angle wrapped to (-pi, pi].
    #[inline]
    pub fn state(&self, t: f64) -> State1d {
        let mut s = self.inner.state(t);
        s.pos = wrap_angle(s.pos);
        s
    }

    /// Orientation at `t` (rad, wrapped).
    #[inline]
    pub fn position(&self, t: f64) -> f64 {
        self.state(t).pos
    }

    /// Angular velocity at `t` (rad/s).
    #[inline]
    pub fn velocity(&self, t: f64) -> f64 {
        self.inner.velocity(t)
    }

    /// Angular acceleration at `t` (rad/s^2).
    #[inline]
    pub fn acceleration(&self, t: f64) -> f64 {
        self.inner.acceleration(t)
    }
}

//! Two-dimensional synchronized bang-bang trajectory (Purwin & D'Andrea 2005).

use crate::one_d::{total_time_only, Traj1d};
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
/// at the same time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Traj2d {
    x: Traj1d,
    y: Traj1d,
    alpha: f64,
}

impl Traj2d {
    /// The synchronized trajectory from `s0` (m) with velocity `v0` (m/s) to rest at `s1` (m).
    /// An initial speed above `vmax` by less than [`OVERSPEED_CLAMP`] is scaled down to
    /// `vmax`.
    ///
    /// Errors: any input NaN or infinite, or invalid limits.
    pub fn new(s0: DVec2, v0: DVec2, s1: DVec2, limits: Limits) -> Result<Self, TrajError> {
        check_finite("s0.x", s0.x)?;
        check_finite("s0.y", s0.y)?;
        check_finite("v0.x", v0.x)?;
        check_finite("v0.y", v0.y)?;
        check_finite("s1.x", s1.x)?;
        check_finite("s1.y", s1.y)?;
        limits.validate()?;
        let speed = v0.length();
        let v0 = if speed > limits.vmax && speed < limits.vmax + OVERSPEED_CLAMP {
            v0 * (limits.vmax / speed)
        } else {
            v0
        };
        Ok(Self::generate(s0, v0, s1, limits.vmax, limits.amax))
    }

    /// Generation without checks (finite inputs, limits > 0).
    pub(crate) fn generate(s0: DVec2, v0: DVec2, s1: DVec2, vmax: f64, amax: f64) -> Self {
        let alpha = find_alpha(s0, v0, s1, vmax, amax);
        Self::with_alpha(s0, v0, s1, vmax, amax, alpha)
    }

    #[inline]
    fn with_alpha(s0: DVec2, v0: DVec2, s1: DVec2, vmax: f64, amax: f64, alpha: f64) -> Self {
        let (sin, cos) = libm::sincos(alpha);
        // Guard against a zero share of the limits: a tiny positive limit keeps 1D valid.
        let cx = cos.max(1e-12);
        let cy = sin.max(1e-12);
        Traj2d {
            x: Traj1d::generate(s0.x, v0.x, s1.x, vmax * cx, amax * cx),
            y: Traj1d::generate(s0.y, v0.y, s1.y, vmax * cy, amax * cy),
            alpha,
        }
    }

    /// Total duration (s): the later of the two axes.
    #[inline]
    pub fn total_time(&self) -> f64 {
        self.x.total_time().max(self.y.total_time())
    }

    /// The angle (rad, in [0, pi/2]) that splits the limits between the axes.
    #[inline]
    pub fn alpha(&self) -> f64 {
        self.alpha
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

/// Finds the split angle alpha where both axes take the same time.
// PLACEHOLDER: plain bisection; to be replaced by a safeguarded root finder.
fn find_alpha(s0: DVec2, v0: DVec2, s1: DVec2, vmax: f64, amax: f64) -> f64 {
    let d = s1 - s0;
    if d.x == 0.0 && v0.x == 0.0 {
        return core::f64::consts::FRAC_PI_2;
    }
    if d.y == 0.0 && v0.y == 0.0 {
        return 0.0;
    }
    let diff = |alpha: f64| {
        let (sin, cos) = libm::sincos(alpha);
        total_time_only(
            s0.x,
            v0.x,
            s1.x,
            vmax * cos.max(1e-12),
            amax * cos.max(1e-12),
        ) - total_time_only(
            s0.y,
            v0.y,
            s1.y,
            vmax * sin.max(1e-12),
            amax * sin.max(1e-12),
        )
    };
    let (mut lo, mut hi) = (0.0, core::f64::consts::FRAC_PI_2);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if diff(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

//! Plain value types shared by every part of the interface: vectors, limits, states.

use sslplan_trajectory::{DVec2, Limits, State1d, State2d};

use crate::status::{invalid, Failure};

/// A point or vector in the field plane (m, m/s or m/s^2 as the field says). The field
/// center is the origin; x points along the field length towards the opponent goal.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct sslplan_vec2 {
    /// x component.
    pub x: f64,
    /// y component.
    pub y: f64,
}

impl From<sslplan_vec2> for DVec2 {
    #[inline]
    fn from(v: sslplan_vec2) -> DVec2 {
        DVec2::new(v.x, v.y)
    }
}

impl From<DVec2> for sslplan_vec2 {
    #[inline]
    fn from(v: DVec2) -> sslplan_vec2 {
        sslplan_vec2 { x: v.x, y: v.y }
    }
}

/// Speed and acceleration limits of a trajectory: `vmax` (m/s, rad/s for orientation) and
/// `amax` (m/s^2, rad/s^2), both finite and in [1e-15, 1e15].
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct sslplan_limits {
    /// Maximum speed (m/s; rad/s for orientation), > 0.
    pub vmax: f64,
    /// Maximum acceleration magnitude (m/s^2; rad/s^2 for orientation), > 0.
    pub amax: f64,
}

impl sslplan_limits {
    /// The checked Rust limits.
    #[inline]
    pub(crate) fn to_rust(self) -> Result<Limits, Failure> {
        Ok(Limits::new(self.vmax, self.amax)?)
    }
}

impl From<Limits> for sslplan_limits {
    #[inline]
    fn from(l: Limits) -> sslplan_limits {
        sslplan_limits {
            vmax: l.vmax,
            amax: l.amax,
        }
    }
}

/// Position, velocity and acceleration of one axis at one time (m, m/s, m/s^2; rad,
/// rad/s, rad/s^2 for orientation).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct sslplan_state1d {
    /// Position (m; rad).
    pub pos: f64,
    /// Velocity (m/s; rad/s).
    pub vel: f64,
    /// Acceleration (m/s^2; rad/s^2).
    pub acc: f64,
}

impl From<State1d> for sslplan_state1d {
    #[inline]
    fn from(s: State1d) -> Self {
        sslplan_state1d {
            pos: s.pos,
            vel: s.vel,
            acc: s.acc,
        }
    }
}

/// Position, velocity and acceleration in the field plane at one time (m, m/s, m/s^2).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct sslplan_state2d {
    /// Position (m).
    pub pos: sslplan_vec2,
    /// Velocity (m/s).
    pub vel: sslplan_vec2,
    /// Acceleration (m/s^2).
    pub acc: sslplan_vec2,
}

impl From<State2d> for sslplan_state2d {
    #[inline]
    fn from(s: State2d) -> Self {
        sslplan_state2d {
            pos: s.pos.into(),
            vel: s.vel.into(),
            acc: s.acc.into(),
        }
    }
}

/// A sample time `t` (s): any number but NaN (before 0 is the start, after the end the
/// end state).
#[inline]
pub(crate) fn sample_time(t: f64) -> Result<f64, Failure> {
    if t.is_nan() {
        Err(invalid(format_args!("t must be a number, got NaN")))
    } else {
        Ok(t)
    }
}

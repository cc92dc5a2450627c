//! Time-optimal bang-bang trajectories with zero end velocity (design paper, section 2.1).
//!
//! * [`Traj1d`]: one axis, from position `s0` and velocity `v0` to rest at `s1`, with
//!   `|v| <= vmax` and `|a| = amax` or `0`.
//! * [`Traj2d`]: two synchronized axes (Purwin & D'Andrea 2005, the paper's reference \[6\]):
//!   the limits are split by an angle `alpha` so that both axes arrive at the same time.
//! * [`TrajOrientation`]: one axis on the angle, the short way round.
//! * [`Composed2d`]: follow one trajectory until `t_switch`, then a second one generated from
//!   the first one's state at `t_switch`.
//! * [`Sampler1d`], [`Sampler2d`], [`SamplerComposed2d`]: one trajectory sampled at many
//!   times at once.
//!
//! Everything is in SI units (m, s, rad, f64), allocation-free and `no_std` (math via `libm`).
//! Bad input (NaN, infinities, limits not > 0, magnitudes beyond [`MAX_MAGNITUDE`] or limits
//! outside [[`MIN_LIMIT`], [`MAX_LIMIT`]], where the arithmetic could overflow) gives a
//! [`TrajError`]; nothing panics and no trajectory holds a NaN.
//!
//! ```
//! use sslplan_trajectory::{Limits, Traj2d};
//! use glam::DVec2;
//! let traj = Traj2d::new(DVec2::ZERO, DVec2::ZERO, DVec2::new(3.0, 1.0), Limits::new(3.0, 3.0)?)?;
//! assert!((traj.position(traj.total_time()) - DVec2::new(3.0, 1.0)).length() < 1e-9);
//! # Ok::<(), sslplan_trajectory::TrajError>(())
//! ```
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod batch;
mod compact;
mod compose;
mod error;
mod one_d;
mod orientation;
mod sampling;
mod two_d;
mod warp;

pub use batch::{Request2d, LANES};
pub use compact::Compact;
pub use compose::Composed2d;
pub use error::TrajError;
pub use glam::DVec2;
pub use one_d::{Part, State1d, Traj1d, MAX_PARTS};
pub use orientation::{wrap_angle, TrajOrientation};
pub use sampling::{Sampler1d, Sampler2d, SamplerComposed2d};
pub use two_d::{State2d, Traj2d};
pub use warp::TimeWarp;

/// Initial speeds above `vmax` by less than this (m/s) are clamped to `vmax` instead of
/// producing a braking phase: they come from numeric drift when replanning every frame.
pub const OVERSPEED_CLAMP: f64 = 0.2;

/// Largest supported magnitude of a position (m, rad) or velocity (m/s, rad/s). Larger
/// finite values are [`TrajError::OutOfRange`]: they would overflow the arithmetic.
pub const MAX_MAGNITUDE: f64 = 1e6;

/// Smallest supported limit (`vmax` in m/s, `amax` in m/s^2).
pub const MIN_LIMIT: f64 = 1e-15;

/// Largest supported limit (`vmax` in m/s, `amax` in m/s^2).
pub const MAX_LIMIT: f64 = 1e15;

/// Velocity and acceleration limits of one trajectory (m/s, m/s^2; rad/s, rad/s^2 for
/// orientation). Both are finite and strictly positive (within [`MIN_LIMIT`], [`MAX_LIMIT`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Maximum speed (m/s), > 0.
    pub vmax: f64,
    /// Maximum acceleration magnitude (m/s^2), > 0.
    pub amax: f64,
}

impl Limits {
    /// Checked limits: both values finite, > 0 and within [[`MIN_LIMIT`], [`MAX_LIMIT`]],
    /// else [`TrajError::InvalidLimit`].
    pub fn new(vmax: f64, amax: f64) -> Result<Self, TrajError> {
        let l = Limits { vmax, amax };
        l.validate()?;
        Ok(l)
    }

    /// Checks that both limits are finite, > 0 and within [[`MIN_LIMIT`], [`MAX_LIMIT`]].
    pub fn validate(&self) -> Result<(), TrajError> {
        if !(self.vmax >= MIN_LIMIT && self.vmax <= MAX_LIMIT) {
            return Err(TrajError::InvalidLimit {
                name: "vmax",
                value: self.vmax,
            });
        }
        if !(self.amax >= MIN_LIMIT && self.amax <= MAX_LIMIT) {
            return Err(TrajError::InvalidLimit {
                name: "amax",
                value: self.amax,
            });
        }
        Ok(())
    }
}

/// The correctly rounded square root (IEEE 754, so the same bits either way): the
/// compiler's intrinsic with `std`, which it can schedule and vectorize (the batched 2D
/// path computes two lanes in one instruction), else `libm` (opaque inline assembly on
/// x86_64).
#[inline(always)]
pub(crate) fn sqrt(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.sqrt()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::sqrt(x)
    }
}

/// `if c { a } else { b }` as bit masks, without a branch: the x86_64 backend turns a
/// select of floats on a combined condition into a branch, which the batched search avoids
/// (its lanes' conditions are random).
#[inline(always)]
pub(crate) fn select(c: bool, a: f64, b: f64) -> f64 {
    let m = (c as u64).wrapping_neg();
    f64::from_bits((a.to_bits() & m) | (b.to_bits() & !m))
}

/// A finite position or velocity within [`MAX_MAGNITUDE`].
pub(crate) fn check_finite(name: &'static str, value: f64) -> Result<(), TrajError> {
    if !value.is_finite() {
        Err(TrajError::NonFinite { name, value })
    } else if value.abs() > MAX_MAGNITUDE {
        Err(TrajError::OutOfRange { name, value })
    } else {
        Ok(())
    }
}

/// A finite value of any magnitude (times, angles before wrapping).
pub(crate) fn check_finite_any(name: &'static str, value: f64) -> Result<(), TrajError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(TrajError::NonFinite { name, value })
    }
}

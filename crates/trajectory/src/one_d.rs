//! One-dimensional time-optimal bang-bang trajectory to rest.

use crate::{check_finite, Limits, TrajError, OVERSPEED_CLAMP};

/// Most constant-acceleration parts a [`Traj1d`] needs: braking from above `vmax`, braking
/// through an overshoot, then accelerate / cruise / decelerate (adjacent parts with the same
/// acceleration are merged).
pub const MAX_PARTS: usize = 5;

/// One constant-acceleration part of a 1D trajectory.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Part {
    /// Time at which the part starts (s, from the trajectory start).
    pub t_start: f64,
    /// Position at `t_start` (m).
    pub s: f64,
    /// Velocity at `t_start` (m/s).
    pub v: f64,
    /// Constant acceleration during the part (m/s^2).
    pub a: f64,
}

/// Position, velocity and acceleration of one axis at one time (m, m/s, m/s^2).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct State1d {
    /// Position (m).
    pub pos: f64,
    /// Velocity (m/s).
    pub vel: f64,
    /// Acceleration (m/s^2).
    pub acc: f64,
}

/// A time-optimal 1D trajectory from `(s0, v0)` to rest at `s1`, stored as at most
/// [`MAX_PARTS`] constant-acceleration parts. `Copy`, 200 bytes, no allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Traj1d {
    parts: [Part; MAX_PARTS],
    n: u8,
    total: f64,
    s1: f64,
}

impl Traj1d {
    /// The time-optimal trajectory from position `s0` (m) and velocity `v0` (m/s) to rest at
    /// `s1` (m). An initial speed above `vmax` by less than [`OVERSPEED_CLAMP`] is clamped to
    /// `vmax`; a larger one is braked down at `amax` first.
    ///
    /// Errors: any input NaN or infinite, or invalid limits.
    pub fn new(s0: f64, v0: f64, s1: f64, limits: Limits) -> Result<Self, TrajError> {
        check_finite("s0", s0)?;
        check_finite("v0", v0)?;
        check_finite("s1", s1)?;
        limits.validate()?;
        let v0 = clamp_overspeed(v0, limits.vmax);
        Ok(Self::generate(s0, v0, s1, limits.vmax, limits.amax))
    }

    /// Generation without input checks or clamping: the inputs must be finite and the limits
    /// > 0. Used by the 2D synchronization, which calls it many times per trajectory.
    #[inline]
    pub(crate) fn generate(s0: f64, v0: f64, s1: f64, vmax: f64, amax: f64) -> Self {
        let mut b = Builder {
            traj: Traj1d {
                parts: [Part::default(); MAX_PARTS],
                n: 0,
                total: 0.0,
                s1,
            },
            t: 0.0,
            s: s0,
            v: v0,
        };
        b.solve(s1, vmax, amax);
        b.finish()
    }

    /// Total duration (s).
    #[inline]
    pub fn total_time(&self) -> f64 {
        self.total
    }

    /// The parts, in time order.
    #[inline]
    pub fn parts(&self) -> &[Part] {
        &self.parts[..self.n as usize]
    }

    /// Target position (m).
    #[inline]
    pub fn target(&self) -> f64 {
        self.s1
    }

    /// State at time `t` (s). `t < 0` gives the start state; `t` beyond the end gives the
    /// target at rest. A NaN `t` is treated as 0.
    #[inline]
    pub fn state(&self, t: f64) -> State1d {
        if t >= self.total {
            return State1d {
                pos: self.s1,
                vel: 0.0,
                acc: 0.0,
            };
        }
        let t = if t > 0.0 { t } else { 0.0 };
        let mut i = self.n as usize - 1;
        while i > 0 && self.parts[i].t_start > t {
            i -= 1;
        }
        let p = &self.parts[i];
        let dt = t - p.t_start;
        State1d {
            pos: p.s + p.v * dt + 0.5 * p.a * dt * dt,
            vel: p.v + p.a * dt,
            acc: p.a,
        }
    }

    /// Position at time `t` (m).
    #[inline]
    pub fn position(&self, t: f64) -> f64 {
        self.state(t).pos
    }

    /// Velocity at time `t` (m/s).
    #[inline]
    pub fn velocity(&self, t: f64) -> f64 {
        self.state(t).vel
    }

    /// Acceleration at time `t` (m/s^2).
    #[inline]
    pub fn acceleration(&self, t: f64) -> f64 {
        self.state(t).acc
    }
}

/// Clamps a speed that exceeds `vmax` by less than [`OVERSPEED_CLAMP`] to `vmax`.
#[inline]
pub(crate) fn clamp_overspeed(v0: f64, vmax: f64) -> f64 {
    let speed = v0.abs();
    if speed > vmax && speed < vmax + OVERSPEED_CLAMP {
        vmax.copysign(v0)
    } else {
        v0
    }
}

/// Only the total time of [`Traj1d::generate`], without storing parts (s).
/// Used by the 2D synchronization in its root finding.
#[inline]
pub(crate) fn total_time_only(s0: f64, v0: f64, s1: f64, vmax: f64, amax: f64) -> f64 {
    let mut t = 0.0;
    let mut s = s0;
    let mut v = v0;
    // Brake down to vmax when faster.
    if v.abs() > vmax {
        let dt = (v.abs() - vmax) / amax;
        let a = -amax.copysign(v);
        s += v * dt + 0.5 * a * dt * dt;
        v = vmax.copysign(v);
        t += dt;
    }
    let d = s1 - s;
    // Mirror so that the target lies in the positive direction.
    let (d, v) = if d < 0.0 { (-d, -v) } else { (d, v) };
    t + time_to_rest_ahead(d, v, vmax, amax)
}

/// Time from velocity `v` (|v| <= vmax) to rest at distance `d >= 0` ahead (s).
#[inline]
fn time_to_rest_ahead(d: f64, v: f64, vmax: f64, amax: f64) -> f64 {
    if v < 0.0 {
        // Moving away: brake to rest first (eq. of motion at +amax), then from rest.
        let tb = -v / amax;
        return tb + time_to_rest_ahead(d + v * v / (2.0 * amax), 0.0, vmax, amax);
    }
    let d_stop = v * v / (2.0 * amax);
    if d_stop > d {
        // Too fast to stop in time: brake to rest beyond the target, then come back.
        let tb = v / amax;
        return tb + time_to_rest_ahead(d_stop - d, 0.0, vmax, amax);
    }
    // Accelerate, maybe cruise, decelerate. Peak speed of the triangle:
    let vp2 = amax * d + 0.5 * v * v;
    let vp = libm::sqrt(vp2);
    if vp <= vmax {
        (vp - v) / amax + vp / amax
    } else {
        let t1 = (vmax - v) / amax;
        let t3 = vmax / amax;
        let d_cruise = d - (vmax * vmax - v * v) / (2.0 * amax) - vmax * vmax / (2.0 * amax);
        t1 + d_cruise / vmax + t3
    }
}

struct Builder {
    traj: Traj1d,
    t: f64,
    s: f64,
    v: f64,
}

impl Builder {
    /// Appends a part of duration `dt` with acceleration `a`, merging with the previous part
    /// when the acceleration is the same.
    #[inline]
    fn push(&mut self, dt: f64, a: f64) {
        if !(dt > 0.0) {
            return;
        }
        let n = self.traj.n as usize;
        let merge = n > 0 && self.traj.parts[n - 1].a == a;
        if !merge {
            // n < MAX_PARTS by construction: at most five distinct consecutive phases.
            let idx = n.min(MAX_PARTS - 1);
            self.traj.parts[idx] = Part {
                t_start: self.t,
                s: self.s,
                v: self.v,
                a,
            };
            self.traj.n = (idx + 1) as u8;
        }
        self.s += self.v * dt + 0.5 * a * dt * dt;
        self.v += a * dt;
        self.t += dt;
    }

    fn solve(&mut self, s1: f64, vmax: f64, amax: f64) {
        if self.v.abs() > vmax {
            let dt = (self.v.abs() - vmax) / amax;
            let a = -amax.copysign(self.v);
            self.push(dt, a);
            self.v = vmax.copysign(self.v);
        }
        let d = s1 - self.s;
        // dir: +1 when the target lies ahead in +s.
        let dir = if d < 0.0 { -1.0 } else { 1.0 };
        let d = d * dir;
        let v = self.v * dir;
        self.ahead(d, v, dir, vmax, amax);
    }

    /// Same case split as [`time_to_rest_ahead`], in mirrored coordinates (`dir` = +-1).
    fn ahead(&mut self, d: f64, v: f64, dir: f64, vmax: f64, amax: f64) {
        if v < 0.0 {
            let tb = -v / amax;
            self.push(tb, amax * dir);
            self.v = 0.0;
            return self.ahead(d + v * v / (2.0 * amax), 0.0, dir, vmax, amax);
        }
        let d_stop = v * v / (2.0 * amax);
        if d_stop > d {
            let tb = v / amax;
            self.push(tb, -amax * dir);
            self.v = 0.0;
            return self.ahead(d_stop - d, 0.0, -dir, vmax, amax);
        }
        let vp = libm::sqrt(amax * d + 0.5 * v * v);
        if vp <= vmax {
            self.push((vp - v) / amax, amax * dir);
            self.push(vp / amax, -amax * dir);
        } else {
            let d_cruise = d - (vmax * vmax - v * v) / (2.0 * amax) - vmax * vmax / (2.0 * amax);
            self.push((vmax - v) / amax, amax * dir);
            self.push(d_cruise / vmax, 0.0);
            self.push(vmax / amax, -amax * dir);
        }
    }

    fn finish(mut self) -> Traj1d {
        if self.traj.n == 0 {
            // Already at rest on the target.
            self.traj.parts[0] = Part {
                t_start: 0.0,
                s: self.traj.s1,
                v: 0.0,
                a: 0.0,
            };
            self.traj.n = 1;
        }
        self.traj.total = self.t;
        self.traj
    }
}

//! One-dimensional time-optimal bang-bang trajectory to rest.

use crate::{check_finite, check_finite_any, Limits, TrajError, OVERSPEED_CLAMP};

/// Most constant-acceleration parts a [`Traj1d`] needs. Every case is at most "accelerate
/// (or brake) / cruise / decelerate": braking from above `vmax`, braking after moving away
/// and braking through an overshoot all use the same acceleration as the part that follows
/// them, and adjacent parts with the same acceleration are merged.
pub const MAX_PARTS: usize = 3;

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
/// [`MAX_PARTS`] constant-acceleration parts. `Copy`, 120 bytes, no allocation.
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
        Self::generate(s0, v0, s1, limits.vmax, limits.amax).checked()
    }

    /// Like [`Traj1d::new`] but without the [`OVERSPEED_CLAMP`]: any `|v0| > vmax` is braked
    /// down at `amax` first. This is what each axis of a [`crate::Traj2d`] does with its
    /// share of the limits.
    ///
    /// Errors: any input NaN or infinite, or invalid limits.
    pub fn new_unclamped(s0: f64, v0: f64, s1: f64, limits: Limits) -> Result<Self, TrajError> {
        check_finite("s0", s0)?;
        check_finite("v0", v0)?;
        check_finite("s1", s1)?;
        limits.validate()?;
        Self::generate(s0, v0, s1, limits.vmax, limits.amax).checked()
    }

    /// Rejects trajectories whose numbers overflowed (finite but extreme inputs, such as
    /// `s1 - s0` beyond `f64::MAX` or a distance of 1e300 m at 1e-300 m/s).
    #[inline]
    pub(crate) fn checked(self) -> Result<Self, TrajError> {
        check_finite_any("total_time", self.total)?;
        for p in self.parts() {
            check_finite_any("part position", p.s)?;
            check_finite_any("part velocity", p.v)?;
        }
        Ok(self)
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

/// One axis as the 2D synchronization sees it: distance `d >= 0` to the target and start
/// velocity `u` towards it (mirrored so the target lies ahead).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Axis {
    pub d: f64,
    pub u: f64,
}

impl Axis {
    /// Mirrors like [`Builder::solve`]: a target at `s1 == s0` counts as ahead.
    #[inline]
    pub(crate) fn new(s0: f64, v0: f64, s1: f64) -> Self {
        let d = s1 - s0;
        if d < 0.0 {
            Axis { d: -d, u: -v0 }
        } else {
            Axis { d, u: v0 }
        }
    }

    /// True when the axis is at rest on its target: it needs no share of the limits.
    #[inline]
    pub(crate) fn at_rest_on_target(&self) -> bool {
        self.d == 0.0 && self.u == 0.0
    }

    /// Total time `T(k)` of [`Traj1d::generate`] with the share `k` (> 0) of the limits,
    /// `vmax_k = k vmax`, `amax_k = k amax`, and its derivative `dT/dk`, in closed form
    /// (same case split as [`Builder::ahead`]). Returns `(T, dT/dk)` in (s, s).
    #[inline]
    pub(crate) fn time_and_slope(&self, k: f64, vmax: f64, amax: f64) -> (f64, f64) {
        let vm = k * vmax;
        let am = k * amax;
        let (d, u) = (self.d, self.u);
        let inv_am = 1.0 / am;
        if u < 0.0 {
            // Moving away: brake to rest (|u| / am), then rest to rest over d + u^2 / (2 am).
            let w = -u;
            let e = d + 0.5 * w * w * inv_am;
            let de = -e_slope(w, inv_am, k);
            let (t, dt) = rest_to_rest(e, de, k, vm, inv_am);
            return (w * inv_am + t, -w * inv_am / k + dt);
        }
        let d_stop = 0.5 * u * u * inv_am;
        if d_stop > d {
            // Too fast to stop in time: brake to rest beyond the target, come back.
            let e = d_stop - d;
            let de = -e_slope(u, inv_am, k);
            let (t, dt) = rest_to_rest(e, de, k, vm, inv_am);
            return (u * inv_am + t, -u * inv_am / k + dt);
        }
        if u > vm {
            // Brake down to vm, cruise, brake to rest: T = u/am + (d - u^2/(2 am)) / vm.
            let cruise = d - d_stop;
            let t = u * inv_am + cruise / vm;
            let dt = (-u * inv_am + (d_stop - cruise) / vm) / k;
            return (t, dt);
        }
        let vp2 = am * d + 0.5 * u * u;
        let vp = libm::sqrt(vp2);
        if vp <= vm {
            // Triangle: T = (2 vp - u) / am.
            let t = (2.0 * vp - u) * inv_am;
            let dt = if vp > 0.0 { (d / vp - t) / k } else { 0.0 };
            (t, dt)
        } else {
            // Trapezoid: T = d/vm + ((vm - u)^2 + vm^2) / (2 am vm).
            let t = d / vm + ((vm - u) * (vm - u) + vm * vm) * 0.5 * inv_am / vm;
            let dt = (-d / vm + u * inv_am - u * u * inv_am / vm) / k;
            (t, dt)
        }
    }
}

/// `-dE/dk` of the braking distance `E = w^2 / (2 am)` with `am = k amax` (m per unit share).
#[inline]
fn e_slope(w: f64, inv_am: f64, k: f64) -> f64 {
    0.5 * w * w * inv_am / k
}

/// Time from rest to rest over `e >= 0` with `vm = k vmax`, `am = k amax`, and its derivative
/// in `k` given `de = dE/dk`.
#[inline]
fn rest_to_rest(e: f64, de: f64, k: f64, vm: f64, inv_am: f64) -> (f64, f64) {
    if e <= 0.0 {
        return (0.0, 0.0);
    }
    let g = e * inv_am;
    let t_vm = vm * inv_am;
    // Peak speed sqrt(am e) <= vm, i.e. e / am <= (vm / am)^2.
    if g <= t_vm * t_vm {
        // Triangle: T = 2 sqrt(e / am).
        let r = libm::sqrt(g);
        (2.0 * r, (de - e / k) * inv_am / r)
    } else {
        // Trapezoid: T = e / vm + vm / am.
        (e / vm + vm * inv_am, (de - e / k) / vm)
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
        if dt.is_nan() || dt <= 0.0 {
            return;
        }
        let n = self.traj.n as usize;
        let merge = n > 0 && self.traj.parts[n - 1].a == a;
        if !merge {
            // n < MAX_PARTS by construction (see MAX_PARTS); the min() only keeps a
            // violated invariant from panicking.
            debug_assert!(n < MAX_PARTS);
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
            let v0 = self.v;
            let dt = (v0.abs() - vmax) / amax;
            let a = -amax.copysign(v0);
            self.push(dt, a);
            // Set exactly: v0 + a dt can round past vmax, even past zero when vmax is tiny
            // compared with |v0|.
            self.v = vmax.copysign(v0);
        }
        let d = s1 - self.s;
        // dir: +1 when the target lies ahead in +s.
        let dir = if d < 0.0 { -1.0 } else { 1.0 };
        let d = d * dir;
        let v = self.v * dir;
        self.ahead(d, v, dir, vmax, amax);
    }

    /// Same case split as [`Axis::time_and_slope`], in mirrored coordinates (`dir` = +-1).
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

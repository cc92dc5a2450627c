//! One-dimensional time-optimal bang-bang trajectory to rest.

use crate::{check_finite, check_finite_any, Limits, TrajError, OVERSPEED_CLAMP};

/// Most constant-acceleration parts a [`Traj1d`] needs. Every case is at most "accelerate
/// (or brake) / cruise / decelerate": braking from above `vmax`, braking after moving away
/// and braking through an overshoot all use the same acceleration as the part that follows
/// them, and adjacent parts with the same acceleration are merged.
pub const MAX_PARTS: usize = 3;

// Traj1d::state counts the slots 1..=3 that have started.
const _: () = assert!(MAX_PARTS == 3);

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
/// [`MAX_PARTS`] constant-acceleration parts. `Copy`, 136 bytes, no allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Traj1d {
    /// The `n` parts, then "at rest on the target from `total` on" in every remaining slot:
    /// sampling picks its part without branches, and the end state is exact.
    parts: [Part; MAX_PARTS + 1],
    n: u8,
}

impl Traj1d {
    /// The time-optimal trajectory from position `s0` (m) and velocity `v0` (m/s) to rest at
    /// `s1` (m). An initial speed above `vmax` by less than [`OVERSPEED_CLAMP`] is clamped to
    /// `vmax`; a larger one is braked down at `amax` first.
    ///
    /// Errors: an input NaN, infinite or beyond [`crate::MAX_MAGNITUDE`], or invalid limits.
    pub fn new(s0: f64, v0: f64, s1: f64, limits: Limits) -> Result<Self, TrajError> {
        check_finite("s0", s0)?;
        check_finite("v0", v0)?;
        check_finite("s1", s1)?;
        limits.validate()?;
        let v0 = clamp_overspeed(v0, limits.vmax);
        let t = Self::generate(s0, v0, s1, limits.vmax, limits.amax);
        t.check()?;
        Ok(t)
    }

    /// Like [`Traj1d::new`] but without the [`OVERSPEED_CLAMP`]: any `|v0| > vmax` is braked
    /// down at `amax` first. This is what each axis of a [`crate::Traj2d`] does with its
    /// share of the limits.
    ///
    /// Errors: an input NaN, infinite or beyond [`crate::MAX_MAGNITUDE`], or invalid limits.
    pub fn new_unclamped(s0: f64, v0: f64, s1: f64, limits: Limits) -> Result<Self, TrajError> {
        check_finite("s0", s0)?;
        check_finite("v0", v0)?;
        check_finite("s1", s1)?;
        limits.validate()?;
        let t = Self::generate(s0, v0, s1, limits.vmax, limits.amax);
        t.check()?;
        Ok(t)
    }

    /// Rejects a trajectory whose numbers overflowed. With inputs within [`MAX_MAGNITUDE`]
    /// and limits within [[`MIN_LIMIT`], [`MAX_LIMIT`]] (even at the 2D synchronization's
    /// smallest share, 1e-12) every intermediate stays below about 1e40, so this is a
    /// cheap last line of defence: the total time is the sum of all part durations.
    ///
    /// [`MAX_MAGNITUDE`]: crate::MAX_MAGNITUDE
    /// [`MIN_LIMIT`]: crate::MIN_LIMIT
    /// [`MAX_LIMIT`]: crate::MAX_LIMIT
    #[inline]
    pub(crate) fn check(&self) -> Result<(), TrajError> {
        check_finite_any("total_time", self.total_time())
    }

    /// Generation without input checks or clamping: the inputs must be finite and the limits
    /// > 0. Used by the 2D synchronization, which calls it many times per trajectory.
    #[inline]
    pub(crate) fn generate(s0: f64, v0: f64, s1: f64, vmax: f64, amax: f64) -> Self {
        let mut t = Traj1d::EMPTY;
        t.generate_into(s0, v0, s1, vmax, amax);
        t
    }

    /// [`Traj1d::generate`] writing into `self` (no copy of the parts).
    #[inline]
    pub(crate) fn generate_into(&mut self, s0: f64, v0: f64, s1: f64, vmax: f64, amax: f64) {
        let mut b = Builder {
            traj: self,
            t: 0.0,
            s: s0,
            v: v0,
            inv_amax: 1.0 / amax,
            n: 0,
            last_a: 0.0,
        };
        b.solve(s1, vmax, amax);
        b.finish(s1);
    }

    pub(crate) const EMPTY: Traj1d = Traj1d {
        parts: [Part {
            t_start: 0.0,
            s: 0.0,
            v: 0.0,
            a: 0.0,
        }; MAX_PARTS + 1],
        n: 0,
    };

    /// Total duration (s).
    #[inline]
    pub fn total_time(&self) -> f64 {
        self.parts[MAX_PARTS].t_start
    }

    /// The parts, in time order.
    #[inline]
    pub fn parts(&self) -> &[Part] {
        &self.parts[..self.n as usize]
    }

    /// Target position (m).
    #[inline]
    pub fn target(&self) -> f64 {
        self.parts[MAX_PARTS].s
    }

    /// State at time `t` (s). `t < 0` gives the start state; `t` beyond the end gives the
    /// target at rest. A NaN `t` is treated as 0.
    #[inline]
    pub fn state(&self, t: f64) -> State1d {
        // max() maps NaN to 0. Parts start in order and the last slot at the end time, so
        // the part containing t is the number of later slots that have started.
        let t = t.max(0.0).min(self.total_time());
        let i = (t >= self.parts[1].t_start) as usize
            + (t >= self.parts[2].t_start) as usize
            + (t >= self.parts[3].t_start) as usize;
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
    /// (same case split as [`Builder::solve`]). `inv_k = 1 / k`. Returns `(T, dT/dk)` (s).
    #[inline(always)]
    pub(crate) fn time_and_slope(&self, k: f64, inv_k: f64, l: &InvLimits) -> (f64, f64) {
        let vm = k * l.vmax;
        let inv_vm = inv_k * l.inv_vmax;
        let inv_am = inv_k * l.inv_amax;
        let (d, u) = (self.d, self.u);
        if u < 0.0 {
            // Moving away: brake to rest (|u| / am), then rest to rest over d + u^2 / (2 am).
            let w = -u;
            let brake = 0.5 * w * w * inv_am;
            let (t, dt) = rest_to_rest(d + brake, -brake * inv_k, inv_k, vm, inv_vm, inv_am);
            return (w * inv_am + t, -w * inv_am * inv_k + dt);
        }
        let d_stop = 0.5 * u * u * inv_am;
        if d_stop > d {
            // Too fast to stop in time: brake to rest beyond the target, come back.
            let (t, dt) = rest_to_rest(d_stop - d, -d_stop * inv_k, inv_k, vm, inv_vm, inv_am);
            return (u * inv_am + t, -u * inv_am * inv_k + dt);
        }
        if u > vm {
            // Brake down to vm, cruise, brake to rest: T = u/am + (d - u^2/(2 am)) / vm.
            let cruise = d - d_stop;
            let t = u * inv_am + cruise * inv_vm;
            let dt = (-u * inv_am + (d_stop - cruise) * inv_vm) * inv_k;
            return (t, dt);
        }
        let vp2 = k * l.amax * d + 0.5 * u * u;
        if vp2 <= vm * vm {
            // Triangle with peak speed vp: T = (2 vp - u) / am. (d / vp as vp d / vp^2: the
            // division does not wait for the square root.)
            let vp = crate::sqrt(vp2);
            let d_vp2 = d / vp2;
            let t = (2.0 * vp - u) * inv_am;
            let dt = if vp > 0.0 {
                (vp * d_vp2 - t) * inv_k
            } else {
                0.0
            };
            (t, dt)
        } else {
            // Trapezoid: T = d/vm + ((vm - u)^2 + vm^2) / (2 am vm).
            let t = d * inv_vm + ((vm - u) * (vm - u) + vm * vm) * 0.5 * inv_am * inv_vm;
            let dt = (-d * inv_vm + u * inv_am - u * u * inv_am * inv_vm) * inv_k;
            (t, dt)
        }
    }

    /// [`Axis::time_and_slope`] without branches, the same bits: every case is computed
    /// and one selected, with the one square root and the one division shared by the cases
    /// that need them. For the batched search, whose lanes run side by side (several
    /// requests' chains overlap, and no mispredicted branch flushes them); a single search
    /// waits on its chain of square roots and divisions, and a predicted branch lets the
    /// root start before the case is known, so it takes the branches.
    #[inline(always)]
    pub(crate) fn time_and_slope_selected(&self, k: f64, inv_k: f64, l: &InvLimits) -> (f64, f64) {
        use crate::select;
        let vm = k * l.vmax;
        let inv_vm = inv_k * l.inv_vmax;
        let inv_am = inv_k * l.inv_amax;
        let (d, u) = (self.d, self.u);
        let w = u.abs();
        let d_stop = 0.5 * w * w * inv_am;
        // Moving away (u < 0) or too fast to stop in time: brake to rest (|u| / am), then
        // rest to rest over e = d + u^2 / (2 am), resp. u^2 / (2 am) - d (coming back).
        let away = u < 0.0;
        let braking = away | (d_stop > d);
        let e = select(away, d + d_stop, d_stop - d);
        let de = -d_stop * inv_k;
        let g = e * inv_am;
        let t_vm = vm * inv_am;
        // Else the triangle's peak speed vp: am d = vp^2 - u^2 / 2.
        let vp2 = k * l.amax * d + 0.5 * u * u;
        // The one square root and division: sqrt(g) and 1 / g (1 / sqrt(g) as sqrt(g) / g)
        // after braking, else vp and d / vp^2 (d / vp as vp d / vp^2).
        let root = crate::sqrt(select(braking, g, vp2));
        let quot = select(braking, 1.0, d) / select(braking, g, vp2);
        // Rest to rest: triangle T = 2 sqrt(e / am) while the peak speed sqrt(am e) <= vm
        // (e / am <= (vm / am)^2), else trapezoid T = e / vm + vm / am; nothing for e <= 0.
        let rest_triangle = g <= t_vm * t_vm;
        let rest_t = select(rest_triangle, 2.0 * root, e * inv_vm + t_vm);
        let rest_dt = select(
            rest_triangle,
            (de - e * inv_k) * inv_am * root * quot,
            (de - e * inv_k) * inv_vm,
        );
        let moves = e > 0.0;
        let (rest_t, rest_dt) = (select(moves, rest_t, 0.0), select(moves, rest_dt, 0.0));
        let braked_t = w * inv_am + rest_t;
        let braked_dt = -w * inv_am * inv_k + rest_dt;
        // Brake down to vm, cruise, brake to rest: T = u/am + (d - u^2/(2 am)) / vm.
        let cruise = d - d_stop;
        let above_t = u * inv_am + cruise * inv_vm;
        let above_dt = (-u * inv_am + (d_stop - cruise) * inv_vm) * inv_k;
        // Triangle with peak speed vp: T = (2 vp - u) / am.
        let tri_t = (2.0 * root - u) * inv_am;
        let tri_dt = select(root > 0.0, (root * quot - tri_t) * inv_k, 0.0);
        // Trapezoid: T = d/vm + ((vm - u)^2 + vm^2) / (2 am vm).
        let trap_t = d * inv_vm + ((vm - u) * (vm - u) + vm * vm) * 0.5 * inv_am * inv_vm;
        let trap_dt = (-d * inv_vm + u * inv_am - u * u * inv_am * inv_vm) * inv_k;
        let triangle = vp2 <= vm * vm;
        let (t, dt) = (
            select(triangle, tri_t, trap_t),
            select(triangle, tri_dt, trap_dt),
        );
        let above = u > vm;
        let (t, dt) = (select(above, above_t, t), select(above, above_dt, dt));
        (select(braking, braked_t, t), select(braking, braked_dt, dt))
    }
}

/// Limits with their reciprocals, computed once per 2D trajectory.
#[derive(Debug, Clone, Copy)]
pub(crate) struct InvLimits {
    pub vmax: f64,
    pub amax: f64,
    pub inv_vmax: f64,
    pub inv_amax: f64,
}

impl InvLimits {
    #[inline]
    pub(crate) fn new(vmax: f64, amax: f64) -> Self {
        InvLimits {
            vmax,
            amax,
            inv_vmax: 1.0 / vmax,
            inv_amax: 1.0 / amax,
        }
    }
}

/// Time from rest to rest over `e >= 0` with `vm = k vmax`, `am = k amax`, and its
/// derivative in `k` given `de = dE/dk`.
#[inline(always)]
fn rest_to_rest(e: f64, de: f64, inv_k: f64, vm: f64, inv_vm: f64, inv_am: f64) -> (f64, f64) {
    if e <= 0.0 {
        return (0.0, 0.0);
    }
    let g = e * inv_am;
    let t_vm = vm * inv_am;
    // Peak speed sqrt(am e) <= vm, i.e. e / am <= (vm / am)^2.
    if g <= t_vm * t_vm {
        // Triangle: T = 2 sqrt(e / am); 1 / sqrt(g) as sqrt(g) / g, in parallel.
        let r = crate::sqrt(g);
        let inv_g = 1.0 / g;
        (2.0 * r, (de - e * inv_k) * inv_am * r * inv_g)
    } else {
        // Trapezoid: T = e / vm + vm / am.
        (e * inv_vm + t_vm, (de - e * inv_k) * inv_vm)
    }
}

/// Builds the parts of a [`Traj1d`]: the state (`t`, `s`, `v`), the number of parts and
/// the last part's acceleration live in registers until [`Builder::finish`] stores them.
struct Builder<'a> {
    traj: &'a mut Traj1d,
    t: f64,
    s: f64,
    v: f64,
    inv_amax: f64,
    /// Parts written so far.
    n: usize,
    /// Acceleration of part `n - 1` (unused while `n == 0`).
    last_a: f64,
}

impl Builder<'_> {
    /// Appends a part of duration `dt` with acceleration `a`, merging with the previous part
    /// when the acceleration is the same.
    #[inline(always)]
    fn push(&mut self, dt: f64, a: f64) {
        if dt.is_nan() || dt <= 0.0 {
            return;
        }
        let n = self.n;
        let merge = n > 0 && self.last_a == a;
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
            self.n = idx + 1;
            self.last_a = a;
        }
        self.s += self.v * dt + 0.5 * a * dt * dt;
        self.v += a * dt;
        self.t += dt;
    }

    /// Braking from above `vmax`, then the case split of [`Axis::time_and_slope`] in
    /// mirrored coordinates (`dir` = +-1): moving away or too fast to stop in time first
    /// brake to rest (and turn round), then a triangle or a trapezoid from that state.
    #[inline(always)]
    fn solve(&mut self, s1: f64, vmax: f64, amax: f64) {
        if self.v.abs() > vmax {
            let v0 = self.v;
            let dt = (v0.abs() - vmax) * self.inv_amax;
            let a = -amax.copysign(v0);
            self.push(dt, a);
            // Set exactly: v0 + a dt can round past vmax, even past zero when vmax is tiny
            // compared with |v0|.
            self.v = vmax.copysign(v0);
        }
        let d = s1 - self.s;
        // dir: +1 when the target lies ahead in +s.
        let mut dir = if d < 0.0 { -1.0 } else { 1.0 };
        let mut d = d * dir;
        let mut v = self.v * dir;
        let ia = self.inv_amax;
        if v < 0.0 {
            // Moving away: brake to rest, then from rest.
            self.push(-v * ia, amax * dir);
            self.v = 0.0;
            d += 0.5 * v * v * ia;
            v = 0.0;
        } else {
            let d_stop = 0.5 * v * v * ia;
            if d_stop > d {
                // Too fast to stop in time: brake to rest beyond the target, then come back.
                self.push(v * ia, -amax * dir);
                self.v = 0.0;
                d = d_stop - d;
                dir = -dir;
                v = 0.0;
            }
        }
        // Accelerate to the peak speed vp (eq. of the triangle: amax d = vp^2 - v^2 / 2).
        let vp = crate::sqrt(amax * d + 0.5 * v * v);
        if vp <= vmax {
            self.push((vp - v) * ia, amax * dir);
            self.push(vp * ia, -amax * dir);
        } else {
            let d_cruise = d - (vmax * vmax - 0.5 * v * v) * ia;
            self.push((vmax - v) * ia, amax * dir);
            self.push(d_cruise / vmax, 0.0);
            self.push(vmax * ia, -amax * dir);
        }
    }

    #[inline(always)]
    fn finish(self, s1: f64) {
        let rest = Part {
            t_start: self.t,
            s: s1,
            v: 0.0,
            a: 0.0,
        };
        // Already at rest on the target (no part): one part, at rest.
        self.traj.n = self.n.max(1) as u8;
        for (i, p) in self.traj.parts.iter_mut().enumerate() {
            if i >= self.n {
                *p = rest;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

        /// The branch-free twin [`Axis::time_and_slope_selected`] gives the same bits as
        /// [`Axis::time_and_slope`] in every case, including the boundaries (at rest,
        /// on the target, a share near zero, limits far apart).
        #[test]
        fn selected_time_and_slope_is_bit_identical(
            d in prop_oneof![Just(0.0), 0.0..6.0f64, 1e-12..1e-6f64, 1e3..1e6f64],
            u in prop_oneof![Just(0.0), -4.0..4.0f64, -1e6..1e6f64],
            k in prop_oneof![Just(1e-12), Just(1.0), 1e-12..1e-6f64, 0.05..1.0f64],
            vmax in prop_oneof![0.5..4.0f64, 1e-9..1e-3f64, 1e3..1e9f64],
            amax in prop_oneof![0.5..5.0f64, 1e-9..1e-3f64, 1e3..1e9f64],
        ) {
            let axis = Axis { d, u };
            let l = InvLimits::new(vmax, amax);
            let (t, dt) = axis.time_and_slope(k, 1.0 / k, &l);
            let (ts, dts) = axis.time_and_slope_selected(k, 1.0 / k, &l);
            prop_assert_eq!(t.to_bits(), ts.to_bits(), "T {} selected {}", t, ts);
            prop_assert_eq!(dt.to_bits(), dts.to_bits(), "dT/dk {} selected {}", dt, dts);
        }

        /// The closed-form slope `dT/dk` of [`Axis::time_and_slope`] against a central
        /// difference of `T(k)`, and `T(k)` against the trajectory the builder generates
        /// with the shares `k vmax`, `k amax`. Every case is drawn: moving away, too fast to
        /// stop, above the shared `vmax`, triangle and trapezoid.
        #[test]
        fn slope_matches_a_central_difference_of_the_time(
            d in 0.0..6.0f64,
            u in -4.0..4.0f64,
            k in 0.05..1.0f64,
            vmax in 0.5..4.0f64,
            amax in 0.5..5.0f64,
        ) {
            let axis = Axis { d, u };
            let l = InvLimits::new(vmax, amax);
            let time = |k: f64| axis.time_and_slope(k, 1.0 / k, &l).0;
            let (t, slope) = axis.time_and_slope(k, 1.0 / k, &l);
            let built = Traj1d::generate(0.0, u, d, k * vmax, k * amax).total_time();
            prop_assert!((t - built).abs() <= 1e-9 * (1.0 + t), "T {} builder {}", t, built);

            let h = 1e-5 * k;
            let forward = (time(k + h) - t) / h;
            let backward = (t - time(k - h)) / h;
            // A case boundary (a kink of T) lies within h: the one-sided slopes differ.
            prop_assume!((forward - backward).abs() <= 1e-3 * (1.0 + slope.abs()));
            let central = (time(k + h) - time(k - h)) / (2.0 * h);
            prop_assert!(
                (slope - central).abs() <= 1e-4 * (1.0 + central.abs()),
                "closed form {} central difference {} (T {})", slope, central, t
            );
        }
    }
}

//! Sampling one trajectory at many times: [`Sampler1d`] and [`Sampler2d`] prepare each
//! phase's coefficients once (a phase is a time span in which no axis changes its part),
//! then evaluate the samples of a phase in a tight loop without branches, which the compiler
//! vectorizes. Sorted times walk the phases in order (one binary search per phase boundary);
//! unsorted times find their phase by counting the boundaries at or before them.
//!
//! The arithmetic is that of [`Traj1d::state`] in the same order (`s + v dt + a/2 dt^2`,
//! `v + a dt`, with `dt` from the clamped time), so the samples equal `state` bit for bit.

use crate::{wrap_angle, Composed2d, Part, TimeWarp, Traj1d, Traj2d, TrajOrientation, MAX_PARTS};
use core::ops::{Add, Mul, Sub};
use glam::DVec2;

/// Most phases of a 1D trajectory: one per part and the rest at the target.
const PHASES_1D: usize = MAX_PARTS + 1;
/// Most phases of a 2D trajectory: every part start of either axis can begin a phase.
const PHASES_2D: usize = 2 * MAX_PARTS + 1;

/// The numbers of one sample: `f64` for one axis, [`DVec2`] for two (both axes at once).
trait Lane: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> {
    /// Numbers per sample (axes).
    const DIM: usize;
    /// The lane whose axis `i` is `f(i)`.
    fn from_fn(f: impl Fn(usize) -> f64) -> Self;
    /// `t` clamped to `[0, total]` on every axis, as [`Traj1d::state`] clamps it.
    fn clamp_time(t: f64, total: Self) -> Self;
    /// Writes the axes into `out` (`DIM` long).
    fn write(self, out: &mut [f64]);
}

impl Lane for f64 {
    const DIM: usize = 1;
    #[inline(always)]
    fn from_fn(f: impl Fn(usize) -> f64) -> Self {
        f(0)
    }
    #[inline(always)]
    fn clamp_time(t: f64, total: Self) -> Self {
        t.max(0.0).min(total)
    }
    #[inline(always)]
    fn write(self, out: &mut [f64]) {
        out[0] = self;
    }
}

impl Lane for DVec2 {
    const DIM: usize = 2;
    #[inline(always)]
    fn from_fn(f: impl Fn(usize) -> f64) -> Self {
        DVec2::new(f(0), f(1))
    }
    #[inline(always)]
    fn clamp_time(t: f64, total: Self) -> Self {
        DVec2::new(t.max(0.0).min(total.x), t.max(0.0).min(total.y))
    }
    #[inline(always)]
    fn write(self, out: &mut [f64]) {
        out.copy_from_slice(&self.to_array());
    }
}

/// One axis's parts, every slot filled (the unused ones at rest on the target from the end
/// time on, as [`Traj1d`] stores them), and the part starts as thresholds on the raw time.
struct AxisParts {
    slots: [Part; MAX_PARTS + 1],
    /// The part at time `t` is the number of thresholds `<= t`. [`Traj1d::state`] counts the
    /// starts `<= t` of `t` clamped to `[0, T]`; on the raw time a start `<= 0` always counts
    /// (`-inf`), one beyond `T` never does (NaN), the others are the start itself.
    thresholds: [f64; MAX_PARTS],
}

impl AxisParts {
    fn new(t: &Traj1d) -> Self {
        let total = t.total_time();
        let rest = Part {
            t_start: total,
            s: t.target(),
            v: 0.0,
            a: 0.0,
        };
        let mut slots = [rest; MAX_PARTS + 1];
        for (slot, p) in slots.iter_mut().zip(t.parts()) {
            *slot = *p;
        }
        let thresholds = core::array::from_fn(|k| {
            let b = slots[k + 1].t_start;
            if b <= 0.0 {
                f64::NEG_INFINITY
            } else if b > total {
                f64::NAN
            } else {
                b
            }
        });
        AxisParts { slots, thresholds }
    }

    /// The part in effect at raw time `t`.
    fn part_at(&self, t: f64) -> &Part {
        &self.slots[self.thresholds.iter().filter(|&&b| b <= t).count()]
    }
}

/// One phase's coefficients, each lane one axis's part (times from the part's start).
#[derive(Debug, Clone, Copy)]
struct Phase<L> {
    t0: L,
    s: L,
    v: L,
    /// Half the acceleration: `0.5 * a`, the first product of `0.5 * a * dt * dt`.
    half_a: L,
    a: L,
}

impl<L: Lane> Phase<L> {
    fn new(parts: &[&Part]) -> Self {
        Phase {
            t0: L::from_fn(|i| parts[i].t_start),
            s: L::from_fn(|i| parts[i].s),
            v: L::from_fn(|i| parts[i].v),
            half_a: L::from_fn(|i| 0.5 * parts[i].a),
            a: L::from_fn(|i| parts[i].a),
        }
    }

    /// The sample at `t` into the rows `pos`, `vel`, `acc` (`L::DIM` long each).
    #[inline(always)]
    fn eval(&self, total: L, t: f64, pos: &mut [f64], vel: &mut [f64], acc: &mut [f64]) {
        let dt = L::clamp_time(t, total) - self.t0;
        (self.s + self.v * dt + self.half_a * dt * dt).write(pos);
        (self.v + self.a * dt).write(vel);
        self.a.write(acc);
    }
}

/// `pos`, `vel`, `acc` as rows of `d` numbers, zipped with the times.
#[inline(always)]
fn rows<'a>(
    d: usize,
    ts: &'a [f64],
    pos: &'a mut [f64],
    vel: &'a mut [f64],
    acc: &'a mut [f64],
) -> impl Iterator<Item = (f64, &'a mut [f64], &'a mut [f64], &'a mut [f64])> {
    let rows = pos
        .chunks_exact_mut(d)
        .zip(vel.chunks_exact_mut(d))
        .zip(acc.chunks_exact_mut(d));
    ts.iter().zip(rows).map(|(&t, ((p, v), a))| (t, p, v, a))
}

/// The phases of a trajectory of `L::DIM` axes, at most `P`.
#[derive(Debug, Clone, Copy)]
struct Phases<L, const P: usize> {
    phases: [Phase<L>; P],
    /// Phase `k < n - 1` ends where phase `k + 1` starts, at `starts[k]` (s, increasing);
    /// the unused ones are infinite.
    starts: [f64; P],
    n: usize,
    /// Each axis's total time: sampling clamps the time to it.
    total: L,
}

impl<L: Lane, const P: usize> Phases<L, P> {
    fn new(axes: &[AxisParts], totals: L) -> Self {
        // Every finite threshold of any axis starts a phase (sorted, without repeats).
        let mut starts = [f64::INFINITY; P];
        let mut m = 0;
        for &b in axes.iter().flat_map(|a| &a.thresholds) {
            if b.is_finite() && !starts[..m].contains(&b) && m + 1 < P {
                let at = starts[..m].partition_point(|&s| s < b);
                starts.copy_within(at..m, at + 1);
                starts[at] = b;
                m += 1;
            }
        }
        let phase_at = |t: f64| {
            let parts: [&Part; 2] =
                core::array::from_fn(|i| axes[i.min(axes.len() - 1)].part_at(t));
            Phase::new(&parts)
        };
        let first = phase_at(f64::NEG_INFINITY);
        let mut phases = [first; P];
        for k in 0..m {
            phases[k + 1] = phase_at(starts[k]);
        }
        Phases {
            phases,
            starts,
            n: m + 1,
            total: totals,
        }
    }

    /// The samples at `ts` (s) into rows of `L::DIM` numbers of `pos`, `vel`, `acc`; as
    /// many as the shortest has rows.
    fn sample_into(&self, ts: &[f64], pos: &mut [f64], vel: &mut [f64], acc: &mut [f64]) {
        let d = L::DIM;
        let n = ts
            .len()
            .min(pos.len() / d)
            .min(vel.len() / d)
            .min(acc.len() / d);
        let ts = &ts[..n];
        // Sorted (no NaN either: a NaN fails every comparison; alone it goes the other way).
        // (One pass without early exit: the compiler vectorizes it.)
        let in_order = ts
            .iter()
            .zip(&ts[1.min(n)..])
            .fold(true, |ok, (a, b)| ok & (a <= b));
        let sorted = in_order && !ts.first().is_some_and(|t| t.is_nan());
        if sorted {
            let mut i = 0;
            for (k, phase) in self.phases[..self.n].iter().enumerate() {
                let end = if k + 1 == self.n {
                    n
                } else {
                    let hi = self.starts[k];
                    i + ts[i..].partition_point(|&t| t < hi)
                };
                let r = i * d..end * d;
                let (p, v, a) = (&mut pos[r.clone()], &mut vel[r.clone()], &mut acc[r]);
                for (t, p, v, a) in rows(d, &ts[i..end], p, v, a) {
                    phase.eval(self.total, t, p, v, a);
                }
                i = end;
            }
        } else {
            for (t, p, v, a) in rows(d, ts, pos, vel, acc) {
                // NaN samples the start, as `state` does (`max` maps it to 0); the unused
                // starts are infinite, counted only by an infinite time.
                let tc = t.max(0.0);
                let k = self
                    .starts
                    .iter()
                    .map(|&s| (s <= tc) as usize)
                    .sum::<usize>();
                self.phases[k.min(self.n - 1)].eval(self.total, t, p, v, a);
            }
        }
    }
}

/// A 1D trajectory (or an orientation) prepared for sampling at many times.
#[derive(Debug, Clone, Copy)]
pub struct Sampler1d {
    phases: Phases<f64, PHASES_1D>,
    /// Wrap the positions to (-pi, pi] (an orientation).
    wrap: bool,
}

impl Sampler1d {
    /// The sampler of `traj`.
    pub fn new(traj: &Traj1d) -> Self {
        Sampler1d {
            phases: Phases::new(&[AxisParts::new(traj)], traj.total_time()),
            wrap: false,
        }
    }

    /// The sampler of an orientation trajectory: angles wrapped like
    /// [`TrajOrientation::state`].
    pub fn orientation(traj: &TrajOrientation) -> Self {
        Sampler1d {
            wrap: true,
            ..Sampler1d::new(traj.unwrapped())
        }
    }

    /// The state at every time of `ts` (s, any order): position, velocity and acceleration
    /// (m, m/s, m/s^2; rad for an orientation) of sample `i` in `pos[i]`, `vel[i]`, `acc[i]`,
    /// equal to `state(ts[i])`. Samples as many times as the shortest slice holds.
    pub fn sample_into(&self, ts: &[f64], pos: &mut [f64], vel: &mut [f64], acc: &mut [f64]) {
        self.phases.sample_into(ts, pos, vel, acc);
        if self.wrap {
            for p in pos.iter_mut().take(ts.len()) {
                *p = wrap_angle(*p);
            }
        }
    }
}

/// A 2D trajectory prepared for sampling at many times.
#[derive(Debug, Clone, Copy)]
pub struct Sampler2d {
    phases: Phases<DVec2, PHASES_2D>,
}

impl Sampler2d {
    /// The sampler of `traj`.
    pub fn new(traj: &Traj2d) -> Self {
        let axes = [AxisParts::new(traj.x()), AxisParts::new(traj.y())];
        let totals = DVec2::new(traj.x().total_time(), traj.y().total_time());
        Sampler2d {
            phases: Phases::new(&axes, totals),
        }
    }

    /// The state at every time of `ts` (s, any order): position, velocity and acceleration
    /// (m, m/s, m/s^2) of sample `i` as `x, y` in `pos[2 i..2 i + 2]`, likewise `vel`, `acc`,
    /// equal to [`Traj2d::state`]`(ts[i])`. Samples as many times as the shortest slice
    /// holds rows.
    pub fn sample_into(&self, ts: &[f64], pos: &mut [f64], vel: &mut [f64], acc: &mut [f64]) {
        self.phases.sample_into(ts, pos, vel, acc);
    }
}

/// Times sampled per run of [`SamplerComposed2d`] (its stack buffers: 4 kB).
const CHUNK: usize = 128;

/// A composed trajectory ([`Composed2d`]) prepared for sampling at many times: each part's
/// [`Sampler2d`] on the runs of times before and after the switch, the time warp (if any)
/// applied around it by the chain rule, in the arithmetic of [`Composed2d::state`], so the
/// samples equal `state` bit for bit. No allocation.
#[derive(Debug, Clone, Copy)]
pub struct SamplerComposed2d {
    first: Sampler2d,
    /// The second part's sampler and the switch time (s, unwarped).
    second: Option<(Sampler2d, f64)>,
    warp: Option<TimeWarp>,
    /// The unwarped path's duration (s).
    path_time: f64,
}

impl SamplerComposed2d {
    /// The sampler of `traj`.
    pub fn new(traj: &Composed2d) -> Self {
        let first = traj.first();
        let second = traj.second();
        SamplerComposed2d {
            first: Sampler2d::new(first),
            second: second.map(|s| (Sampler2d::new(s), traj.t_switch())),
            warp: traj.warp().copied(),
            path_time: match second {
                Some(s) => traj.t_switch() + s.total_time(),
                None => first.total_time(),
            },
        }
    }

    /// The state at every time of `ts` (s, any order) into rows of `pos`, `vel`, `acc` as
    /// [`Sampler2d::sample_into`] writes them, equal to [`Composed2d::state`]`(ts[i])`.
    /// Samples as many times as the shortest slice holds rows.
    pub fn sample_into(&self, ts: &[f64], pos: &mut [f64], vel: &mut [f64], acc: &mut [f64]) {
        let n = ts
            .len()
            .min(pos.len() / 2)
            .min(vel.len() / 2)
            .min(acc.len() / 2);
        let Some(w) = &self.warp else {
            self.path_into(&ts[..n], pos, vel, acc);
            return;
        };
        let (mut sigma, mut rate, mut rate_dot) = ([0.0; CHUNK], [0.0; CHUNK], [0.0; CHUNK]);
        for start in (0..n).step_by(CHUNK) {
            let end = (start + CHUNK).min(n);
            let m = end - start;
            for (i, &t) in ts[start..end].iter().enumerate() {
                (sigma[i], rate[i], rate_dot[i]) = w.at(t);
            }
            // At rest once the path ends: its end state, not scaled.
            let ended = |i: usize| sigma[i] >= self.path_time;
            let path: [f64; CHUNK] = core::array::from_fn(|i| {
                if i < m && ended(i) {
                    self.path_time
                } else {
                    sigma[i]
                }
            });
            let (p, v, a) = (
                &mut pos[2 * start..2 * end],
                &mut vel[2 * start..2 * end],
                &mut acc[2 * start..2 * end],
            );
            self.path_into(&path[..m], p, v, a);
            for i in (0..m).filter(|&i| !ended(i)) {
                let sv = DVec2::new(v[2 * i], v[2 * i + 1]);
                let sa = DVec2::new(a[2 * i], a[2 * i + 1]);
                (sv * rate[i]).write(&mut v[2 * i..2 * i + 2]);
                (sa * (rate[i] * rate[i]) + sv * rate_dot[i]).write(&mut a[2 * i..2 * i + 2]);
            }
        }
    }

    /// The unwarped path at the times `ts` (s): the first part's sampler before the switch,
    /// the second's (on the times since the switch) from it on, run by run.
    fn path_into(&self, ts: &[f64], pos: &mut [f64], vel: &mut [f64], acc: &mut [f64]) {
        let Some((second, t_switch)) = &self.second else {
            self.first.sample_into(ts, pos, vel, acc);
            return;
        };
        let mut shifted = [0.0; CHUNK];
        let mut i = 0;
        while i < ts.len() {
            let after = ts[i] >= *t_switch;
            let mut j = i + 1;
            while j < ts.len() && j - i < CHUNK && (ts[j] >= *t_switch) == after {
                j += 1;
            }
            let (p, v, a) = (
                &mut pos[2 * i..2 * j],
                &mut vel[2 * i..2 * j],
                &mut acc[2 * i..2 * j],
            );
            if after {
                for (s, &t) in shifted.iter_mut().zip(&ts[i..j]) {
                    *s = t - t_switch;
                }
                second.sample_into(&shifted[..j - i], p, v, a);
            } else {
                self.first.sample_into(&ts[i..j], p, v, a);
            }
            i = j;
        }
    }
}

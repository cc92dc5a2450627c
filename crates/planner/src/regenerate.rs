//! A plan generated again from another state: the same intermediate destination, switch
//! time and destination (section 2.4's two-part trajectory), as a robot's own trajectory
//! generation does when it starts from where it really is; and a plan driven slower along
//! its own path for its safety verdict (section 2.6: slow down, emergency brake), so that
//! slowing down never changes where the robot goes.

use crate::{PlanResult, Safety};
use glam::DVec2;
use sslplan_trajectory::{Composed2d, Limits, TimeWarp, Traj2d};

/// Spacing (s) and most samples of the path's speed for its peak ([`peak_speed`]): the
/// peak is missed by at most `amax * 0.01` s.
const PEAK_STEP: f64 = 0.02;
const PEAK_SAMPLES: usize = 512;

impl PlanResult {
    /// The plan's trajectory generated from `pos` (m) with `vel` (m/s) under `limits`:
    /// the direct trajectory to [`PlanResult::dest`], or the first part to the intermediate
    /// destination and from [`PlanResult::t_switch`] on the second to `dest`. `None` when
    /// the generator rejects the input (non-finite state, bad limits).
    pub fn regenerate(&self, pos: DVec2, vel: DVec2, limits: Limits) -> Option<Composed2d> {
        match self.intermediate_destination {
            None => Traj2d::new(pos, vel, self.dest, limits)
                .map(Composed2d::single)
                .ok(),
            Some(idest) => Traj2d::new(pos, vel, idest, limits)
                .and_then(|first| Composed2d::new(first, self.t_switch, self.dest, limits))
                .ok(),
        }
    }

    /// `traj` (what the robot drives of this plan) with the plan's safety verdict applied
    /// on the same path: unchanged when free; for a slow-down, driven no faster than the
    /// reduced limit ([`slow_along`]); for the emergency brake, stopped on the path as fast
    /// as `limits.amax` allows ([`brake_along`]).
    pub fn with_verdict(&self, traj: Composed2d, limits: Limits) -> Composed2d {
        match self.safety {
            Safety::Free => traj,
            Safety::ReduceSpeed { vmax, .. } => slow_along(traj, vmax, limits),
            Safety::EmergencyBrake { .. } => brake_along(traj, limits),
        }
    }
}

/// The highest speed (m/s) of `traj` sampled every 0.02 s (at most 512 samples) over
/// `[0, horizon]` s, at least 1e-3.
fn peak_speed(traj: &Composed2d, horizon: f64) -> f64 {
    let end = traj.total_time().min(horizon.max(0.0));
    let n = ((end / PEAK_STEP).ceil() as usize).clamp(1, PEAK_SAMPLES);
    let mut peak = 1e-3_f64;
    for i in 0..=n {
        let t = end * i as f64 / n as f64;
        peak = peak.max(traj.velocity(t).length());
    }
    peak
}

/// How fast (1/s^2) the rate of a warp must fall so that the speed along `traj` falls at
/// `limits.amax` from the start (`d|v|/dt = a_t sigma'^2 - |p'| fall`, with the path's own
/// tangential acceleration `a_t` at the start counted when it speeds up), and at least
/// `limits.amax / peak`. The robot re-plans every tick and each plan's warp starts at rate
/// 1, so only this first-tick deceleration decides how fast it really slows down.
fn start_fall(traj: &Composed2d, peak: f64, limits: Limits) -> f64 {
    let s = traj.state(0.0);
    let speed = s.vel.length();
    let base = limits.amax / peak;
    if speed.is_nan() || speed <= 1e-3 {
        return base;
    }
    let a_t = (s.acc.dot(s.vel) / speed).max(0.0);
    base.max((limits.amax + a_t) / speed)
}

/// `traj` driven slower along its path so that its speed stays at most `vmax` (m/s; the
/// path's sampled peak speed counts): the rate falls from 1 to `vmax / peak`; while the
/// robot is faster than `vmax` its speed falls at `limits.amax` ([`start_fall`]), else
/// with an along-path deceleration of at most `limits.amax` (`|p'| sigma'' <= amax`).
/// Unchanged when already slow enough or on bad input.
pub fn slow_along(traj: Composed2d, vmax: f64, limits: Limits) -> Composed2d {
    if !(vmax.is_finite() && limits.amax.is_finite() && limits.amax > 0.0) {
        return traj;
    }
    let peak = peak_speed(&traj, f64::INFINITY);
    let fall = if traj.velocity(0.0).length() > vmax {
        start_fall(&traj, peak, limits)
    } else {
        limits.amax / peak
    };
    match TimeWarp::new(vmax.max(0.0) / peak, fall) {
        Some(w) => traj.slowed(w),
        None => traj,
    }
}

/// `traj` stopped on its path: the rate falls to 0 so that the speed falls at
/// `limits.amax` from the start ([`start_fall`], at least `amax / peak` with the fastest
/// sampled speed until the stop), so the robot comes to rest within `peak / amax` s at a
/// point of the path, and a robot that brakes again at every tick slows down as with a
/// straight brake. Unchanged on bad limits.
pub fn brake_along(traj: Composed2d, limits: Limits) -> Composed2d {
    if !(limits.amax.is_finite() && limits.amax > 0.0) {
        return traj;
    }
    // The stop covers at most sigma = peak / (2 amax) <= vmax / (2 amax) of the path.
    let horizon = 0.5 * limits.vmax.max(0.0) / limits.amax;
    let peak = peak_speed(&traj, horizon);
    match TimeWarp::new(0.0, start_fall(&traj, peak, limits)) {
        Some(w) => traj.slowed(w),
        None => traj,
    }
}

//! What a planner-controlled robot executes for a plan when it follows plans exactly: the
//! plan itself, regenerated from the true state when the planner started elsewhere, with
//! the safety verdict applied.

use glam::DVec2;
use sslplan_planner::{PlanResult, Safety};
use sslplan_trajectory::{Composed2d, Limits, Traj2d};

/// A trajectory from rest to the same point: stays at `p`.
pub(crate) fn stationary(p: DVec2) -> Composed2d {
    let l = Limits {
        vmax: 1.0,
        amax: 1.0,
    };
    let t = Traj2d::new(p, DVec2::ZERO, p, l).unwrap_or_else(|_| {
        Traj2d::new(DVec2::ZERO, DVec2::ZERO, DVec2::ZERO, l).expect("finite zero trajectory")
    });
    Composed2d::single(t)
}

/// The trajectory a robot at `pos` (m) with `vel` (m/s) executes for a plan: the planned
/// trajectory itself when it starts there (the noise-free case, executed exactly as the
/// paper assumes); otherwise, when the planner started from a measured or assumed state that
/// differs from the true one, the same plan (intermediate destination, switch time,
/// destination) generated from the true state, as the robot's own trajectory generation
/// would do. The robot's motion thus never jumps.
pub fn executable(plan: &PlanResult, pos: DVec2, vel: DVec2, limits: Limits) -> Composed2d {
    const SAME: f64 = 1e-6;
    if (plan.start_pos - pos).length() < SAME && (plan.start_vel - vel).length() < SAME {
        return plan.trajectory;
    }
    plan.regenerate(pos, vel, limits).unwrap_or(plan.trajectory)
}

/// What the robot executes for a plan: [`executable`], and with `apply_safety` the safety
/// verdict on top: a reduced velocity limit regenerates the plan under that limit, an
/// emergency brake stops along the current velocity at full deceleration.
pub fn command(
    plan: &PlanResult,
    pos: DVec2,
    vel: DVec2,
    limits: Limits,
    apply_safety: bool,
) -> Composed2d {
    if !apply_safety {
        return executable(plan, pos, vel, limits);
    }
    match plan.safety {
        Safety::Free => executable(plan, pos, vel, limits),
        Safety::ReduceSpeed { vmax, .. } => {
            let reduced = Limits {
                vmax: vmax.clamp(1e-3, limits.vmax),
                amax: limits.amax,
            };
            // Faster than the reduced limit now: the trajectory brakes down to it.
            plan.regenerate(pos, vel, reduced)
                .unwrap_or_else(|| executable(plan, pos, vel, limits))
        }
        Safety::EmergencyBrake { .. } => {
            // The stopping point at full deceleration along the velocity: the time-optimal
            // trajectory there brakes all the way.
            let speed = vel.length();
            let stop = pos + vel * (speed / (2.0 * limits.amax));
            Traj2d::new(pos, vel, stop, limits)
                .map(Composed2d::single)
                .unwrap_or_else(|_| executable(plan, pos, vel, limits))
        }
    }
}

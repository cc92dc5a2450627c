//! What a planner-controlled robot executes for a plan when it follows plans exactly: the
//! plan itself, regenerated from the true state when the planner started elsewhere, with
//! the safety verdict applied.

use glam::DVec2;
use sslplan_planner::PlanResult;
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
/// verdict on top, along the same path ([`PlanResult::with_verdict`]): a reduced velocity
/// limit drives it slower, an emergency brake stops on it at full deceleration.
pub fn command(
    plan: &PlanResult,
    pos: DVec2,
    vel: DVec2,
    limits: Limits,
    apply_safety: bool,
) -> Composed2d {
    let traj = executable(plan, pos, vel, limits);
    if apply_safety {
        plan.with_verdict(traj, limits)
    } else {
        traj
    }
}

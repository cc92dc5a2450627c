//! Whether a slow-down verdict (section 2.6) is safe to act on: the plan slowed along its
//! own path ([`crate::slow_along`]) must meet an obstacle at rest no sooner than the plan.
//! On the same path it reaches every point later, so this holds unless the plan already
//! ends inside such an obstacle; the check stays as a guard.

use crate::obstacle::{ObstacleEntry, ObstacleSet};
use crate::{PlanResult, Safety};
use glam::DVec2;
use sslplan_trajectory::{Composed2d, Limits};
use sslplan_world::RobotId;

/// How far ahead (s) and in which steps (s) [`first_contact_at_rest`] looks.
const CONTACT_LOOKAHEAD: f64 = 2.0;
const CONTACT_STEP: f64 = 0.01;

/// The first time (s, sampled every 0.01 s up to 2 s) at which `traj` enters an obstacle
/// of `obstacles` at rest (static shapes, resting opponents, our robots other than `id` at
/// the end of their trajectories); infinity when never. Moving robots are left out: the
/// slow-down is there for them.
pub fn first_contact_at_rest(obstacles: &ObstacleSet, id: RobotId, traj: &Composed2d) -> f64 {
    let steps = (CONTACT_LOOKAHEAD / CONTACT_STEP).round() as usize;
    for i in 0..=steps {
        let t = i as f64 * CONTACT_STEP;
        let p = traj.state(t).pos;
        let inside = obstacles.entries().iter().any(|e| {
            let at_rest = match e {
                ObstacleEntry::OwnRobot(o) => {
                    o.id != id && o.time_offset >= o.trajectory.total_time()
                }
                ObstacleEntry::Opponent(o) => o.vel == DVec2::ZERO,
                ObstacleEntry::Ball(_) => false,
                e => e.is_static(),
            };
            at_rest && e.shape_at(t).contains(p)
        });
        if inside {
            return t;
        }
    }
    f64::INFINITY
}

/// Whether the slow-down `plan` asks for is no less safe than the plan: the plan slowed
/// along its path to the reduced limit ([`PlanResult::with_verdict`]) meets an obstacle at
/// rest no sooner than the plan itself. `false` when the verdict is not a slow-down.
pub fn slow_down_is_safe(
    obstacles: &ObstacleSet,
    id: RobotId,
    limits: Limits,
    plan: &PlanResult,
) -> bool {
    if !matches!(plan.safety, Safety::ReduceSpeed { .. }) {
        return false;
    }
    let slow = plan.with_verdict(plan.trajectory, limits);
    first_contact_at_rest(obstacles, id, &slow)
        >= first_contact_at_rest(obstacles, id, &plan.trajectory)
}

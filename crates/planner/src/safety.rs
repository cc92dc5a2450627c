//! The safety verdict on the chosen trajectory (section 2.6, which gives no numbers): slow
//! down for a collision soon, brake for one very soon at speed.

use crate::obstacle::ObstacleKind;
use crate::rating::RatedCandidate;
use crate::{PlannerParams, Safety};
use glam::DVec2;
use sslplan_trajectory::Limits;

/// Section 2.6: slow down or brake for a collision soon on the chosen trajectory.
pub(crate) fn safety_verdict(
    p: &PlannerParams,
    chosen: &RatedCandidate,
    start_vel: DVec2,
    limits: Limits,
) -> Safety {
    let (Some(t), Some(kind)) = (
        chosen.collision.first_collision_time,
        chosen.collision.first_collision_kind,
    ) else {
        return Safety::Free;
    };
    let speed = start_vel.length();
    if t <= p.emergency_brake_time && speed > p.emergency_brake_speed {
        return Safety::EmergencyBrake {
            time_to_collision: t,
            kind,
        };
    }
    let horizon = match kind {
        ObstacleKind::OwnRobot | ObstacleKind::Opponent | ObstacleKind::Ball => p.slow_down_time,
        _ => p.slow_down_time_static,
    };
    if t <= horizon {
        Safety::ReduceSpeed {
            vmax: (p.slow_down_factor * limits.vmax).max(1e-3),
            time_to_collision: t,
            kind,
        }
    } else {
        Safety::Free
    }
}

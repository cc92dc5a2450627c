//! The penalty of a candidate, equations (1) to (6) of the paper, side by side with what
//! the search needs around it: a lower bound of it for skipping candidates that cannot win
//! (with the time bound of [`crate::bound`]), and the penalty a continuation of the previous
//! plan is compared by (hysteresis grace, ours).

use crate::{CollisionInfo, Penalty, PlannerParams};
use glam::DVec2;

/// The penalty of eq. (1) to (6) from a candidate's collision stepping: `total_time` (s),
/// its position at the lookahead (m; its target when it ends sooner), and the time of its
/// first collision-free step `first_free_time` (s), from which eq. (4) counts.
pub(crate) fn penalty_of(
    p: &PlannerParams,
    total_time: f64,
    pos_at_lookahead: DVec2,
    dest: DVec2,
    info: &CollisionInfo,
    first_free_time: f64,
) -> Penalty {
    let t_cl = p.collision_lookahead;
    let front_present = info.front_collision_duration > 0.0;
    let collision_present =
        info.always_colliding || front_present || info.first_collision_time.is_some();
    let mut pen = Penalty {
        total_time, // eq. (1)
        ..Penalty::default()
    };
    if collision_present {
        pen.collision = p.collision_penalty; // eq. (2)
    }
    if total_time >= t_cl {
        pen.far_collision = (pos_at_lookahead - dest).length().max(0.0); // eq. (3)
    }
    if let Some(first_collision_time) = info.first_collision_time {
        // eq. (4), the first collision time counted from the first non-colliding step
        pen.first_collision = (t_cl - (first_collision_time - first_free_time)).max(0.0);
    }
    if !info.always_colliding {
        // eq. (5)
        pen.front_collision = p.front_collision_factor * info.front_collision_duration;
    }
    // eq. (6)
    pen.total = pen.total_time
        + pen.collision
        + pen.far_collision
        + pen.first_collision
        + pen.front_collision;
    pen
}

/// What stepping the first trajectory (shared by all switch times of one intermediate
/// destination) has shown about the steps before a switch time.
#[derive(Debug, Clone, Copy)]
pub(crate) enum KnownBeforeSwitch {
    /// An intermediate collision at step `first_collision_step` after the front collision
    /// that ends at step `first_free_step`: eq. (2), (4) and (5) are known.
    IntermediateCollision {
        first_free_step: usize,
        first_collision_step: usize,
    },
    /// The start lies inside an obstacle: a collision is present, eq. (2).
    StartColliding,
    /// Nothing that adds to the bound.
    Nothing,
}

/// A lower bound of a candidate's penalty, eq. (6), from `time_bound` (s, a lower bound of
/// its total time, eq. (1)) and what is known before its switch time; and whether the
/// candidate is known to collide.
pub(crate) fn penalty_lower_bound(
    p: &PlannerParams,
    time_bound: f64,
    known: KnownBeforeSwitch,
) -> (f64, bool) {
    let dt = p.collision_step;
    match known {
        KnownBeforeSwitch::IntermediateCollision {
            first_free_step,
            first_collision_step,
        } => {
            // eq. (2) + eq. (4) + eq. (5)
            let known_terms = p.collision_penalty
                + (p.collision_lookahead - (first_collision_step - first_free_step) as f64 * dt)
                    .max(0.0)
                + p.front_collision_factor * first_free_step as f64 * dt;
            (time_bound + known_terms, true)
        }
        KnownBeforeSwitch::StartColliding => (time_bound + p.collision_penalty, true),
        KnownBeforeSwitch::Nothing => (time_bound, false),
    }
}

/// Where the grace of the previous plan's continuation starts (s from now): the last
/// `previous_collision_grace` seconds of the lookahead, or from `committed_collision_time`
/// on when the previous call already chose a continuation with a graced collision.
pub(crate) fn grace_start(p: &PlannerParams, committed: bool) -> f64 {
    let late = p.collision_lookahead - p.previous_collision_grace;
    if committed && p.previous_collision_grace > 0.0 {
        late.min(p.committed_collision_time)
    } else {
        late
    }
}

/// The penalty a continuation of the previous plan is compared by (hysteresis, ours): eq.
/// (6) without eq. (2) and (4) when its only collision lies in the last
/// `previous_collision_grace` seconds of the lookahead, and without eq. (2) when it lies
/// from `grace_start` on (collisions with moving obstacles only with
/// `committed_moving_obstacles`).
pub(crate) fn continuation_penalty(
    p: &PlannerParams,
    grace_start: f64,
    penalty: &Penalty,
    collision: &CollisionInfo,
) -> f64 {
    let late = p.collision_lookahead - p.previous_collision_grace;
    let graced_from = if collision.first_collision_moving && !p.committed_moving_obstacles {
        late
    } else {
        grace_start.min(late)
    };
    match collision.first_collision_time {
        Some(first_collision_time)
            if first_collision_time >= graced_from
                && collision.front_collision_duration == 0.0
                && !collision.always_colliding =>
        {
            if first_collision_time >= late {
                penalty.total - penalty.collision - penalty.first_collision
            } else {
                penalty.total - penalty.collision
            }
        }
        _ => penalty.total,
    }
}

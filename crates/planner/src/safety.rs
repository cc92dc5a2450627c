//! The safety verdict on the chosen trajectory (section 2.6, which gives no numbers): slow
//! down for a collision soon, brake for one very soon at speed, and never drive deeper
//! into an obstacle the robot already is in faster than the emergency brake speed.

use crate::obstacle::ObstacleKind;
use crate::obstacle_samples::Samples;
use crate::rating::RatedCandidate;
use crate::{PlannerParams, Safety};
use glam::DVec2;
use sslplan_trajectory::{Composed2d, Limits};

/// Section 2.6 and ours: the verdict on the chosen trajectory.
///
/// * The start lies inside an obstacle (a front collision, or every step collides): when
///   every step collides, or the trajectory's first collision step ends deeper in an
///   obstacle the start lies in than the start itself (against that obstacle at that step),
///   the robot must not drive on at speed: the emergency brake above
///   `emergency_brake_speed`, else a velocity limit of at most `emergency_brake_speed`.
///   A trajectory that leads out is judged by its intermediate collision as below. Inside
///   a game state's zone ([`ObstacleKind::RuleZone`], no body) only driving deeper counts.
/// * An intermediate collision within `emergency_brake_time` at a speed above
///   `emergency_brake_speed`: the emergency brake; within `slow_down_time` (robots, ball) or
///   `slow_down_time_static` (the rest): the velocity limit `slow_down_factor * vmax`.
/// * Ours: a first collision with a moving opponent at a closing speed above
///   `moving_brake_closing_speed` brakes sooner, at any speed ([`closing_brake_due`]); with
///   `own_closing`, a moving robot of ours too (the priority map's check against every
///   robot: a lower robot that does not get out of the way is braked for like an opponent);
///   a near miss of a moving opponent, closer than `moving_brake_clearance` beyond its
///   circle ([`near_miss_brake_due`]), brakes before any collision.
pub(crate) fn safety_verdict(
    p: &PlannerParams,
    chosen: &RatedCandidate,
    trajectory: &Composed2d,
    sampled: &Samples<'_>,
    (start_vel, limits): (DVec2, Limits),
    own_closing: bool,
) -> Safety {
    let speed = start_vel.length();
    let c = &chosen.collision;
    if c.always_colliding || c.front_collision_duration > 0.0 {
        let deeper = deeper_into_start_obstacle(p, sampled, trajectory);
        // A game state's zone is no body to run into: a robot inside it leaves at full
        // speed as long as it does not drive deeper in.
        let zone = c.first_collision_kind == Some(ObstacleKind::RuleZone);
        let stuck_kind = if c.always_colliding && !zone {
            deeper.or(c.first_collision_kind)
        } else {
            deeper
        };
        if let Some(kind) = stuck_kind {
            return inside_verdict(p, speed, limits, kind);
        }
    }
    let near_miss = near_miss_brake_due(p, sampled, trajectory, start_vel, limits);
    let (Some(t), Some(kind)) = (c.first_collision_time, c.first_collision_kind) else {
        return match near_miss {
            Some(t) => Safety::EmergencyBrake {
                time_to_collision: t,
                kind: ObstacleKind::Opponent,
            },
            None => Safety::Free,
        };
    };
    if let Some(tm) = near_miss.filter(|&tm| tm < t) {
        return Safety::EmergencyBrake {
            time_to_collision: tm,
            kind: ObstacleKind::Opponent,
        };
    }
    let closing_kind =
        kind == ObstacleKind::Opponent || (own_closing && kind == ObstacleKind::OwnRobot);
    let closing_brake = closing_kind
        && c.first_collision_moving
        && closing_brake_due(p, sampled, trajectory, (start_vel, limits), t, kind);
    if closing_brake || (t <= p.emergency_brake_time && speed > p.emergency_brake_speed) {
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

/// Ours, for a moving robot (an opponent, or with the priority map one of ours) of `kind`
/// first hit at `t`: the closing speed along the line of centres just before the contact
/// (our planned velocity against the nearest such robot's predicted one)
/// above `moving_brake_closing_speed` calls for braking once `t` is no longer than the time
/// to shed the excess at `amax`, plus `moving_brake_margin`. Only while we approach it.
fn closing_brake_due(
    p: &PlannerParams,
    s: &Samples<'_>,
    trajectory: &Composed2d,
    (start_vel, limits): (DVec2, Limits),
    t: f64,
    kind: ObstacleKind,
) -> bool {
    if s.n_steps < 2 {
        return false;
    }
    let nc = s.n_circles;
    let k = ((t / p.collision_step).round() as usize).clamp(1, s.n_steps - 1);
    let at = trajectory.position(t);
    let nearest = (0..nc)
        .filter(|&j| s.circle_kind[j] == kind && s.counts(j))
        .min_by(|&a, &b| {
            let da = (s.center(k, a) - at).length_squared();
            let db = (s.center(k, b) - at).length_squared();
            da.total_cmp(&db)
        });
    let Some(j) = nearest else {
        return false;
    };
    let (then, before) = (s.center(k, j), s.center(k - 1, j));
    let obstacle_vel = (then - before) / p.collision_step;
    // The line of centres one step before the contact: at the contact step the centres
    // may already overlap deeply (3 m/s closing covers 0.3 m in a 0.1 s step).
    let t_before = (k - 1) as f64 * p.collision_step;
    let n = (before - trajectory.position(t_before)).normalize_or_zero();
    if start_vel.dot(n) <= 0.0 {
        return false;
    }
    let closing = (trajectory.velocity(t) - obstacle_vel).dot(n);
    let excess = closing - p.moving_brake_closing_speed;
    excess > 0.0 && t <= excess / limits.amax + p.moving_brake_margin
}

/// Ours: the first near miss of a moving opponent along `trajectory` that calls for the
/// moving brake, as its time (s). Per collision step `k` and opponent circle, the closest
/// distance between the trajectory and the circle's centre over the step (both linear
/// between the samples) below its radius plus `moving_brake_clearance` is a near miss at
/// the step's start; it is due as [`closing_brake_due`] says for a collision (the closing
/// speed along the line of centres at the step's start, our planned velocity against the
/// circle's, while we approach it). Opponents standing still (circle moving slower than
/// 0.1 m/s) do not count. `None` when off (clearance 0) or none is due.
fn near_miss_brake_due(
    p: &PlannerParams,
    s: &Samples<'_>,
    trajectory: &Composed2d,
    start_vel: DVec2,
    limits: Limits,
) -> Option<f64> {
    if p.moving_brake_clearance <= 0.0 || s.n_steps < 2 || limits.amax <= 0.0 {
        return None;
    }
    let nc = s.n_circles;
    let dt = p.collision_step;
    let mut before = trajectory.position(0.0);
    for k in 1..s.n_steps {
        let t0 = (k - 1) as f64 * dt;
        let at = trajectory.position(k as f64 * dt);
        for j in (0..nc).filter(|&j| s.circle_kind[j] == ObstacleKind::Opponent && s.counts(j)) {
            let (c0, c1) = (s.center(k - 1, j), s.center(k, j));
            let obstacle_vel = (c1 - c0) / dt;
            if obstacle_vel.length_squared() < 0.01 {
                continue;
            }
            // Relative position (opponent minus us) at both ends of the step.
            let (a, b) = (c0 - before, c1 - at);
            let d = b - a;
            let u = if d.length_squared() > 0.0 {
                (-a.dot(d) / d.length_squared()).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let closest = (a + d * u).length();
            let reach = s.r2[k * nc + j].max(0.0).sqrt() + p.moving_brake_clearance;
            if closest >= reach {
                continue;
            }
            let n = a.normalize_or_zero();
            if start_vel.dot(n) <= 0.0 {
                continue;
            }
            let closing = (trajectory.velocity(t0) - obstacle_vel).dot(n);
            let excess = closing - p.moving_brake_closing_speed;
            if excess > 0.0 && t0 <= excess / limits.amax + p.moving_brake_margin {
                return Some(t0);
            }
        }
        before = at;
    }
    None
}

/// Inside an obstacle of `kind` without a way out: brake at speed, else drive no faster
/// than the emergency brake speed (and the usual slow-down limit).
fn inside_verdict(p: &PlannerParams, speed: f64, limits: Limits, kind: ObstacleKind) -> Safety {
    if speed > p.emergency_brake_speed {
        Safety::EmergencyBrake {
            time_to_collision: 0.0,
            kind,
        }
    } else {
        Safety::ReduceSpeed {
            vmax: (p.slow_down_factor * limits.vmax)
                .min(p.emergency_brake_speed)
                .max(1e-3),
            time_to_collision: 0.0,
            kind,
        }
    }
}

/// The kind of an obstacle the start lies in (at step 0) that the trajectory's position at
/// the first collision step lies deeper in than the start (signed distances to the
/// obstacle as it is at that step, so that an obstacle moving on its own does not count as
/// the robot's doing), if any.
fn deeper_into_start_obstacle(
    p: &PlannerParams,
    s: &Samples<'_>,
    trajectory: &Composed2d,
) -> Option<ObstacleKind> {
    let k = 1.min(s.n_steps.saturating_sub(1));
    let start = trajectory.position(0.0);
    let next = trajectory.position(k as f64 * p.collision_step);
    let (no, nc) = (s.n_others, s.n_circles);
    for j in 0..no {
        let (now, then) = (s.others[j], s.others[k * no + j]);
        if now.contains(start) && then.signed_distance(next) < then.signed_distance(start) {
            return Some(s.other_kind[j]);
        }
    }
    for j in (0..nc).filter(|&j| s.counts(j)) {
        let (now, then) = (s.center(0, j), s.center(k, j));
        let inside = (start - now).length_squared() < s.r2[j];
        if inside && (next - then).length_squared() < (start - then).length_squared() {
            return Some(s.circle_kind[j]);
        }
    }
    None
}

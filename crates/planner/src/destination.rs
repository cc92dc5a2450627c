//! The destination (section 2.6): moved out of defense areas and into the field border
//! obstacle before planning, and whether any obstacle comes near it at all (then no
//! candidate can end inside one, which saves stepping candidates backwards from their end).

use crate::obstacle::{ObstacleEntry, ObstacleSet, Shape};
use crate::obstacle_samples::{counts_for, Samples};
use crate::{PlanRequest, PlannerParams};
use glam::DVec2;
use sslplan_trajectory::Limits;
use sslplan_world::RobotId;

/// Whether every step's obstacles stay clear of the destination by more than a trajectory
/// can be away from it in its last two collision steps (it ends at rest with acceleration at
/// most `amax`, so within `amax (2 dt)^2 / 2`), plus the obstacle's own motion in a step.
/// Then no candidate's last step collides, hence none has a back collision.
pub(crate) fn destination_clear(
    params: &PlannerParams,
    s: &Samples<'_>,
    dest: DVec2,
    limits: Limits,
) -> bool {
    let dt = params.collision_step;
    let reach = 0.5 * limits.amax * (2.0 * dt) * (2.0 * dt) + 1e-6;
    if params.batched_stepping {
        let others = &s.others[..s.n_steps * s.n_others];
        return !others.iter().any(|o| o.signed_distance(dest) <= reach)
            && circles_clear(s, dest, reach);
    }
    for k in 0..s.n_steps {
        for shape in &s.others[k * s.n_others..(k + 1) * s.n_others] {
            if shape.signed_distance(dest) <= reach {
                return false;
            }
        }
        for j in 0..s.n_circles {
            let c = s.circles[k * s.n_circles + j];
            let moved = if k > 0 {
                (c.center - s.circles[(k - 1) * s.n_circles + j].center).length()
            } else {
                0.0
            };
            let r = c.radius_sq.sqrt() + reach + moved;
            if (dest - c.center).length_squared() <= r * r {
                return false;
            }
        }
    }
    true
}

/// The circle part of [`destination_clear`] from the coordinate arrays, a whole step's
/// circles at a time without branches (the loop the compiler vectorizes): the same
/// arithmetic in the same order, so the same verdict bit for bit.
fn circles_clear(s: &Samples<'_>, dest: DVec2, reach: f64) -> bool {
    let nc = s.n_circles;
    fn row(v: &[f64], k: usize, nc: usize) -> &[f64] {
        &v[k * nc..(k + 1) * nc]
    }
    for k in 0..s.n_steps {
        let (cx, cy, r2) = (row(s.cx, k, nc), row(s.cy, k, nc), row(s.r2, k, nc));
        let kp = k.saturating_sub(1);
        let (px, py) = (row(s.cx, kp, nc), row(s.cy, kp, nc));
        let mut near = false;
        let mask = s.mask.map(|m| &m[..nc]);
        for j in 0..nc {
            let counts = mask.is_none_or(|m| m[j]);
            let moved = if k > 0 {
                let (mx, my) = (cx[j] - px[j], cy[j] - py[j]);
                (mx * mx + my * my).sqrt()
            } else {
                0.0
            };
            let r = r2[j].sqrt() + reach + moved;
            let (dx, dy) = (dest.x - cx[j], dest.y - cy[j]);
            near |= (dx * dx + dy * dy <= r * r) & counts;
        }
        if near {
            return false;
        }
    }
    true
}

/// Passes of [`project_destination`] at most (bounds the work when obstacles overlap).
const PROJECTION_PASSES: usize = 4;

/// The destination the planner plans to (section 2.6 and ours): the nearest point of the
/// requested one that the robot may occupy now. Each pass moves it into the allowed area of
/// every field border, out of every defense area ([`project_out_of_limits`]), then out of
/// every standing robot or ball obstacle that counts for the robot as it is now (not its
/// own, not one neglected by the priority map; moving ones and other static shapes keep
/// it, see [`at_rest`]): a circle is left
/// radially, through the side facing the robot's position when the destination
/// is its center; other shapes through their nearest side, `clearance` m beyond the border.
/// Passes repeat until nothing moves, at most [`PROJECTION_PASSES`] times. So a robot asked
/// for a point an obstacle occupies approaches it as closely as the obstacle allows and
/// stops there; once the obstacle leaves, the next call plans to the requested point again.
pub(crate) fn project_destination(
    req: &PlanRequest,
    obstacles: &ObstacleSet,
    clearance: f64,
) -> DVec2 {
    let dest = req.dest;
    let mut d = dest;
    for _ in 0..PROJECTION_PASSES {
        let limited = project_out_of_limits(d, req.id, obstacles, clearance);
        let moved = project_out_of_blockers(limited, req, obstacles, clearance);
        let done = moved == d;
        d = moved;
        if done {
            break;
        }
    }
    if d.is_finite() {
        d
    } else {
        dest
    }
}

/// Whether an entry is something that may stand on a destination: a robot, or the ball's
/// restricted circle during STOP. The ball itself is not: skills drive to the ball on
/// purpose (a kicker or placer asks for a point at the ball), so a destination in the ball
/// zone stays a back collision and is reached. Other shapes (static circles, rectangles,
/// custom obstacles) keep the destination too.
fn is_blocker(e: &ObstacleEntry) -> bool {
    matches!(
        e,
        ObstacleEntry::OwnRobot(_) | ObstacleEntry::Opponent(_) | ObstacleEntry::BallRestriction(_)
    )
}

/// A blocker counts as standing when its center moves less than this within
/// [`REST_CHECK_TIME`] (m).
const AT_REST: f64 = 0.01;
/// See [`AT_REST`] (s).
const REST_CHECK_TIME: f64 = 1.0;

/// Whether the obstacle stands (its center moves less than [`AT_REST`] within
/// [`REST_CHECK_TIME`]). A robot crossing the destination keeps it: the robot waits for it
/// by the back collision instead of chasing a point that moves with the crossing robot.
fn at_rest(e: &ObstacleEntry) -> bool {
    let center = |s: Shape| match s {
        Shape::Circle { center, .. } => Some(center),
        Shape::Rect { rect, .. } => Some(rect.center()),
        _ => None,
    };
    match (center(e.shape_at(0.0)), center(e.shape_at(REST_CHECK_TIME))) {
        (Some(a), Some(b)) => (a - b).length() < AT_REST,
        _ => true,
    }
}

/// Moves `d` out of every standing blocker ([`is_blocker`]) that counts for the robot, as it is now
/// (at t = 0).
fn project_out_of_blockers(
    d: DVec2,
    req: &PlanRequest,
    obstacles: &ObstacleSet,
    clearance: f64,
) -> DVec2 {
    let from = req.pos;
    let mut d = d;
    let blockers = obstacles.entries().iter();
    for e in blockers.filter(|e| is_blocker(e) && counts_for(req, e)) {
        let shape = e.shape_at(0.0);
        if !shape.contains(d) || !at_rest(e) {
            continue;
        }
        d = match shape {
            Shape::Circle { center, radius } => {
                let away = [d - center, from - center, DVec2::X]
                    .into_iter()
                    .find(|v| v.length() > 1e-9)
                    .unwrap_or(DVec2::X)
                    .normalize();
                center + away * (radius + clearance)
            }
            // Not reached by the built-in blockers (circles now); kept for any shape.
            other => other.project_out(d, clearance),
        };
    }
    d
}

/// Projects the destination out of defense areas and into the field border obstacle: first
/// into the allowed area of every field border, then out of every defense area through the
/// nearest side whose point is allowed by all of them (the nearest side when none is).
/// Areas that exempt robot `id` (its own defense area for the goalkeeper) are skipped.
fn project_out_of_limits(
    dest: DVec2,
    id: RobotId,
    obstacles: &ObstacleSet,
    clearance: f64,
) -> DVec2 {
    let is_limit = |e: &ObstacleEntry| {
        matches!(
            e,
            ObstacleEntry::DefenseArea(_) | ObstacleEntry::FieldBorder(_)
        ) && !e.as_obstacle().exempts(id)
    };
    let allowed = |p: DVec2| {
        !obstacles
            .entries()
            .iter()
            .filter(|e| is_limit(e))
            .any(|e| e.shape_at(0.0).contains(p))
    };
    let mut d = dest;
    for e in obstacles.entries() {
        if let ObstacleEntry::FieldBorder(_) = e {
            d = e.shape_at(0.0).project_out(d, clearance);
        }
    }
    for e in obstacles.entries() {
        if let (ObstacleEntry::DefenseArea(_), Shape::Rect { rect, margin }) = (e, e.shape_at(0.0))
        {
            if !e.shape_at(0.0).contains(d) || e.as_obstacle().exempts(id) {
                continue;
            }
            let r = rect.grown(margin + clearance);
            let sides = [
                DVec2::new(r.min.x, d.y),
                DVec2::new(r.max.x, d.y),
                DVec2::new(d.x, r.min.y),
                DVec2::new(d.x, r.max.y),
            ];
            let mut best: Option<DVec2> = None;
            let mut nearest = sides[0];
            for c in sides {
                if c.distance(d) < nearest.distance(d) {
                    nearest = c;
                }
                if allowed(c) && best.is_none_or(|b| c.distance(d) < b.distance(d)) {
                    best = Some(c);
                }
            }
            d = best.unwrap_or(nearest);
        }
    }
    d
}

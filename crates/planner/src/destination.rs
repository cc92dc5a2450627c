//! The destination (section 2.6): moved out of defense areas and into the field border
//! obstacle before planning, and whether any obstacle comes near it at all (then no
//! candidate can end inside one, which saves stepping candidates backwards from their end).

use crate::obstacle::{ObstacleEntry, ObstacleSet, Shape};
use crate::obstacle_samples::SampledObstacles;
use crate::PlannerParams;
use glam::DVec2;
use sslplan_trajectory::Limits;

/// Whether every step's obstacles stay clear of the destination by more than a trajectory
/// can be away from it in its last two collision steps (it ends at rest with acceleration at
/// most `amax`, so within `amax (2 dt)^2 / 2`), plus the obstacle's own motion in a step.
/// Then no candidate's last step collides, hence none has a back collision.
pub(crate) fn destination_clear(
    params: &PlannerParams,
    s: &SampledObstacles,
    dest: DVec2,
    limits: Limits,
) -> bool {
    let dt = params.collision_step;
    let reach = 0.5 * limits.amax * (2.0 * dt) * (2.0 * dt) + 1e-6;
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

/// Projects the destination out of defense areas and into the field border obstacle: first
/// into the allowed area of every field border, then out of every defense area through the
/// nearest side whose point is allowed by all of them (the nearest side when none is).
pub(crate) fn project_destination(dest: DVec2, obstacles: &ObstacleSet, clearance: f64) -> DVec2 {
    let is_limit = |e: &ObstacleEntry| {
        matches!(
            e,
            ObstacleEntry::DefenseArea(_) | ObstacleEntry::FieldBorder(_)
        )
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
            if !e.shape_at(0.0).contains(d) {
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
    if d.is_finite() {
        d
    } else {
        dest
    }
}

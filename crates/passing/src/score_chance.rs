//! `p_goal`, the score chance (TIGERs ETDP 2017, section 2.2 "The Score Chance"): the widest
//! part of the opponent goal, between the posts, that a shot from the target sees free of
//! opponents, as an angle.
//!
//! Method: every opponent (a disc of radius robot + ball) casts a shadow onto the goal line
//! `x = goal.x` as seen from the target. The part of the disc in front of the goal line is
//! convex, so its shadow is one interval, bounded by the tangent rays where the tangent point
//! lies in front of the line and by the disc's chord on the line otherwise (a keeper standing
//! on the line). The free parts of `[y_lo, y_hi]` are the gaps between the merged shadows;
//! gaps are compared by angle through cross products, so at most one `atan2` is taken.

use sslplan_world::DVec2;

use crate::situation::MAX_OPPONENTS;

/// The opening of the opponent goal: the goal line `x` and the inner post edges (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GoalLine {
    /// x of the goal line (m).
    pub x: f64,
    /// y of the lower post's inner edge (m).
    pub y_lo: f64,
    /// y of the upper post's inner edge (m).
    pub y_hi: f64,
}

impl GoalLine {
    /// The opponent goal (positive x) of a field.
    pub fn opponent_goal(field: &sslplan_world::Field) -> GoalLine {
        let (lo, hi) = field.opponent_goal_posts();
        GoalLine {
            x: lo.x,
            y_lo: lo.y,
            y_hi: hi.y,
        }
    }
}

/// The widest free gap as the pair `(cross, dot)` of the two rays to its ends, so that its
/// angle is `atan2(cross, dot)`; `None` when the goal is fully covered or not visible.
#[inline]
fn widest_gap(
    target: DVec2,
    goal: &GoalLine,
    blockers: &[DVec2],
    radius: f64,
) -> Option<(f64, f64)> {
    let dx = goal.x - target.x;
    // behind or on the goal line (or NaN): the opening is not visible
    let visible = dx > 0.0 && goal.y_hi > goal.y_lo;
    if !visible {
        return None;
    }
    let r = radius.max(0.0);
    let r2 = r * r;
    // the rays to the posts, for culling blockers outside the goal's cone
    let to_lo = DVec2::new(dx, goal.y_lo - target.y);
    let to_hi = DVec2::new(dx, goal.y_hi - target.y);
    // a center is beyond a post ray by more than r when its cross product with the ray
    // exceeds r |ray|; compared squared, without a square root
    let r2_lo = r2 * to_lo.length_squared();
    let r2_hi = r2 * to_hi.length_squared();
    let mut shadows = [(0.0f64, 0.0f64); MAX_OPPONENTS];
    let mut n = 0usize;
    for &c in blockers.iter().take(MAX_OPPONENTS) {
        let v = c - target;
        // entirely behind the goal line, behind the target, above or below the cone
        if c.x - r >= goal.x || v.x + r <= 0.0 {
            continue;
        }
        let above = to_hi.perp_dot(v);
        let below = to_lo.perp_dot(v);
        if (above >= 0.0 && above * above >= r2_hi) || (below <= 0.0 && below * below >= r2_lo) {
            continue;
        }
        let d2 = v.length_squared();
        if d2 <= r2 {
            return None; // the target lies inside an opponent
        }
        // tangent vectors from the target to the tangent points: (L v +- r perp(v)) L / d^2;
        // kept without the positive factor L / d^2, which cancels in the slopes, so the tangent
        // point lies behind the goal line when t.x L / d^2 > dx, i.e. t.x L > dx d^2
        let l = (d2 - r2).sqrt();
        let pv = v.perp();
        let t_up = v * l + pv * r;
        let t_dn = v * l - pv * r;
        let behind = dx * d2;
        // half chord of the disc on the goal line, used when a tangent point lies behind it
        let chord = || (r2 - (goal.x - c.x) * (goal.x - c.x)).max(0.0).sqrt();
        let upper = if t_up.x <= 0.0 {
            f64::INFINITY
        } else if t_up.x * l > behind {
            c.y + chord()
        } else {
            target.y + dx * t_up.y / t_up.x
        };
        let lower = if t_dn.x <= 0.0 {
            f64::NEG_INFINITY
        } else if t_dn.x * l > behind {
            c.y - chord()
        } else {
            target.y + dx * t_dn.y / t_dn.x
        };
        let (lo, hi) = (lower.max(goal.y_lo), upper.min(goal.y_hi));
        if lo < hi {
            // insertion sort by lower end
            let mut i = n;
            while i > 0 && shadows[i - 1].0 > lo {
                shadows[i] = shadows[i - 1];
                i -= 1;
            }
            shadows[i] = (lo, hi);
            n += 1;
        }
    }
    let mut best: Option<(f64, f64)> = None;
    let mut consider = |y1: f64, y2: f64| {
        // rays (dx, y1 - ty) and (dx, y2 - ty): cross and dot
        let cross = dx * (y2 - y1);
        let dot = dx * dx + (y1 - target.y) * (y2 - target.y);
        // angle(cross, dot) > angle(best) for angles in (0, pi)
        if best.is_none_or(|(bc, bd)| bd * cross - bc * dot > 0.0) {
            best = Some((cross, dot));
        }
    };
    let mut free_from = goal.y_lo;
    for &(lo, hi) in &shadows[..n] {
        if lo > free_from {
            consider(free_from, lo);
        }
        free_from = free_from.max(hi);
    }
    if goal.y_hi > free_from {
        consider(free_from, goal.y_hi);
    }
    best
}

/// `atan2(cross, dot)` for `cross >= 0`; narrow gaps (`cross <= dot / 4`, angles below
/// 0.245 rad, the common case far from the goal) by the series
/// `atan t = t - t^3/3 + t^5/5 - ... - t^11/11`, whose error is below `t^13 / 13 < 1e-9`.
#[inline]
fn gap_angle(cross: f64, dot: f64) -> f64 {
    if dot > 0.0 && cross <= 0.25 * dot {
        let t = cross / dot;
        let t2 = t * t;
        t * (1.0
            - t2 * (1.0 / 3.0
                - t2 * (1.0 / 5.0 - t2 * (1.0 / 7.0 - t2 * (1.0 / 9.0 - t2 * (1.0 / 11.0))))))
    } else {
        cross.atan2(dot)
    }
}

/// The widest free angle (rad) of the goal opening seen from `target`, with every blocker a
/// disc of `radius` (m) around its center. 0 when the target is on or behind the goal line or
/// inside a blocker. At most [`MAX_OPPONENTS`] blockers are considered.
pub fn free_goal_angle(target: DVec2, goal: &GoalLine, blockers: &[DVec2], radius: f64) -> f64 {
    match widest_gap(target, goal, blockers, radius) {
        Some((cross, dot)) => cross.atan2(dot),
        None => 0.0,
    }
}

/// `p_goal` = min(1, free angle / `full_angle`), `full_angle` in rad (0.2 in the ETDP 2017).
/// `cos_full`/`sin_full` are `full_angle`'s cosine and sine, precomputed by the caller so that
/// targets with a free angle above `full_angle` need no `atan2`.
#[inline]
pub(crate) fn p_goal_fast(
    target: DVec2,
    goal: &GoalLine,
    blockers: &[DVec2],
    radius: f64,
    full_angle: f64,
    cos_full: f64,
    sin_full: f64,
) -> f64 {
    match widest_gap(target, goal, blockers, radius) {
        Some((cross, dot)) => {
            if cos_full * cross - sin_full * dot >= 0.0 {
                1.0
            } else {
                (gap_angle(cross, dot) / full_angle).clamp(0.0, 1.0)
            }
        }
        None => 0.0,
    }
}

/// `p_goal` = min(1, free angle / `full_angle`) (TIGERs ETDP 2017), `full_angle` in rad.
pub fn p_goal(
    target: DVec2,
    goal: &GoalLine,
    blockers: &[DVec2],
    radius: f64,
    full_angle: f64,
) -> f64 {
    let usable = full_angle > 0.0 && full_angle < std::f64::consts::PI;
    if !usable {
        return 0.0;
    }
    let (s, c) = full_angle.sin_cos();
    p_goal_fast(target, goal, blockers, radius, full_angle, c, s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn gap_angle_is_atan2(cross in 0.0..10.0f64, dot in -10.0..10.0f64) {
            prop_assert!((gap_angle(cross, dot) - cross.atan2(dot)).abs() < 2e-9);
        }
    }
}

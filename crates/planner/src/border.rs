//! The hard field border (ours, beyond section 2.6): how far a candidate's whole trajectory
//! leaves the area the field border obstacles allow, found exactly from its
//! constant-acceleration parts rather than at the collision steps, so that a path that
//! crosses the border after the lookahead or between steps counts too.

use crate::obstacle::{ObstacleEntry, ObstacleSet, Shape};
use glam::DVec2;
use sslplan_trajectory::{Composed2d, Traj1d, Traj2d};
use sslplan_world::Rect;

/// A trajectory leaving the allowed area by at most this much more than its start (m)
/// counts as staying in it (rounding, and the chord error of sampled states).
pub(crate) const BORDER_TOLERANCE: f64 = 1e-3;

/// The area every field border obstacle of the set allows (their intersection), `None`
/// when there is none (or they leave nothing).
pub(crate) fn allowed_area(obstacles: &ObstacleSet) -> Option<Rect> {
    let mut area: Option<Rect> = None;
    for e in obstacles.entries() {
        if let (ObstacleEntry::FieldBorder(_), Shape::Outside { rect }) = (e, e.shape_at(0.0)) {
            area = Some(match area {
                None => rect,
                Some(a) => Rect {
                    min: a.min.max(rect.min),
                    max: a.max.min(rect.max),
                },
            });
        }
    }
    area.filter(|a| a.min.x <= a.max.x && a.min.y <= a.max.y)
}

/// How far `p` lies outside `area` along either axis (m; 0 inside).
pub(crate) fn point_excursion(p: DVec2, area: Rect) -> f64 {
    let below = area.min - p;
    let above = p - area.max;
    below.max(above).max_element().max(0.0)
}

/// The range `(min, max)` of positions of `traj` over `[0, t_end]` (s, m): its values at
/// the ends and at every turning point (velocity zero within a part).
fn range_1d(traj: &Traj1d, t_end: f64) -> (f64, f64) {
    let t_end = t_end.clamp(0.0, traj.total_time());
    let s0 = traj.position(0.0);
    let s1 = traj.position(t_end);
    let (mut lo, mut hi) = (s0.min(s1), s0.max(s1));
    for part in traj.parts() {
        if part.a != 0.0 {
            let t = part.t_start - part.v / part.a;
            if t > part.t_start && t < t_end {
                let s = traj.position(t);
                lo = lo.min(s);
                hi = hi.max(s);
            }
        }
    }
    (lo, hi)
}

/// How far the part of `traj` over `[0, t_end]` gets outside `area` (m; 0 when it stays).
fn excursion_2d(traj: &Traj2d, t_end: f64, area: Rect) -> f64 {
    let (x_lo, x_hi) = range_1d(traj.x(), t_end);
    let (y_lo, y_hi) = range_1d(traj.y(), t_end);
    [
        area.min.x - x_lo,
        x_hi - area.max.x,
        area.min.y - y_lo,
        y_hi - area.max.y,
    ]
    .into_iter()
    .fold(0.0, f64::max)
}

/// How far the whole trajectory (both parts, to its end) gets outside `area` (m).
pub(crate) fn excursion(traj: &Composed2d, area: Rect) -> f64 {
    let first = excursion_2d(traj.first(), traj.t_switch(), area);
    match traj.second() {
        Some(second) => first.max(excursion_2d(second, second.total_time(), area)),
        None => first,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use sslplan_trajectory::Limits;

    fn area() -> Rect {
        Rect::from_corners(DVec2::new(-2.0, -1.5), DVec2::new(2.0, 1.5))
    }

    proptest! {
        /// The exact excursion matches a dense sampling of the motion (independent).
        #[test]
        fn excursion_matches_dense_sampling(
            px in -1.9..1.9f64, py in -1.4..1.4f64, vx in -3.0..3.0f64, vy in -3.0..3.0f64,
            ix in -4.0..4.0f64, iy in -3.0..3.0f64, dx in -1.9..1.9f64, dy in -1.4..1.4f64,
            ts in 0.0..2.0f64,
        ) {
            let l = Limits { vmax: 3.0, amax: 3.0 };
            let first = Traj2d::new(DVec2::new(px, py), DVec2::new(vx, vy), DVec2::new(ix, iy), l).unwrap();
            let traj = Composed2d::new(first, ts, DVec2::new(dx, dy), l).unwrap();
            let n = 20_000;
            let total = traj.total_time();
            let sampled = (0..=n)
                .map(|i| point_excursion(traj.position(total * i as f64 / n as f64), area()))
                .fold(0.0, f64::max);
            let exact = excursion(&traj, area());
            // Sampling can only miss a peak by what the motion covers in one sample step.
            let step = 3.0 * total / n as f64;
            prop_assert!(exact >= sampled - 1e-9, "exact {exact} sampled {sampled}");
            prop_assert!(exact <= sampled + step + 1e-9, "exact {exact} sampled {sampled}");
        }
    }
}

//! Collision stepping (section 2.3): whether a trajectory collides at one collision step,
//! with the point check of the paper or the swept check (ours, default) that tests the
//! motion since the previous step.

use crate::obstacle::{ObstacleKind, Shape};
use crate::obstacle_samples::{Samples, WINDOW};
use crate::{PlanCounters, PlannerParams};
use glam::DVec2;
use sslplan_world::Rect;

/// Marks a window whose culled circle list is not built yet.
const NOT_BUILT: u32 = u32::MAX;

/// Positions of one trajectory at the collision steps, with its culled circle lists.
#[derive(Debug, Clone, Default)]
pub(crate) struct StepTrack {
    /// Positions at the steps; `positions[..filled]` are valid, `n` steps in all.
    pub(crate) positions: Vec<DVec2>,
    pub(crate) filled: usize,
    pub(crate) n: usize,
    /// Culled circle indices per window: `near[w * n_circles ..][.. near_len[w]]`.
    near: Vec<u16>,
    near_len: Vec<u32>,
}

impl StepTrack {
    /// Sizes the buffers for a call (they only grow).
    pub(crate) fn prepare(&mut self, n_windows: usize, n_circles: usize, n_steps: usize) {
        self.positions.resize(n_steps, DVec2::ZERO);
        self.positions.truncate(n_steps);
        self.near.resize(n_windows * n_circles, 0);
        self.near_len.resize(n_windows, NOT_BUILT);
        self.near_len.truncate(n_windows);
    }

    /// Starts a new trajectory of `n` steps; positions are computed when first needed.
    #[inline]
    pub(crate) fn start(&mut self, n: usize) {
        self.n = n.min(self.positions.len());
        self.filled = 0;
        for l in self.near_len.iter_mut() {
            *l = NOT_BUILT;
        }
    }

    /// Positions of the steps `0..upto` are known after this.
    #[inline]
    fn ensure(&mut self, upto: usize, dt: f64, position: &impl Fn(f64) -> DVec2) {
        let upto = upto.min(self.n);
        while self.filled < upto {
            self.positions[self.filled] = position(self.filled as f64 * dt);
            self.filled += 1;
        }
    }

    /// The circles near the track in window `w` (built on first use).
    #[inline]
    fn circles_near(&mut self, s: &Samples<'_>, w: usize) -> &[u16] {
        let nc = s.n_circles;
        if self.near_len[w] == NOT_BUILT {
            // The window's steps and the step before it (the swept check reaches back).
            let k0 = (w * WINDOW).saturating_sub(1);
            let k1 = ((w + 1) * WINDOW).min(self.filled);
            let n = s.circles_near(
                &self.positions[k0..k1.max(k0)],
                w,
                &mut self.near[w * nc..(w + 1) * nc],
            );
            self.near_len[w] = n as u32;
        }
        &self.near[w * nc..w * nc + self.near_len[w] as usize]
    }
}

/// Whether the trajectory of `track` (positions from `position`) collides at step `k`, and
/// the kind of the obstacle hit. With the swept check (default) step `k > 0` tests the
/// motion since step `k - 1`: relative to each circle (exact for motion linear within a
/// step), and for the other shapes the segment between the two positions against the shape
/// at step `k` (exact for shapes at rest); without it only the point. The motion is
/// taken as linear within a step: a trajectory with acceleration at most `amax` deviates
/// from that chord by at most `amax dt^2 / 8` (3.75 mm at 3 m/s^2 and 0.1 s), which bounds
/// what the swept check can miss or add.
pub(crate) fn collision_at_step(
    params: &PlannerParams,
    s: &Samples<'_>,
    track: &mut StepTrack,
    position: &impl Fn(f64) -> DVec2,
    counters: &mut PlanCounters,
    k: usize,
) -> Option<ObstacleKind> {
    counters.steps += 1;
    let w = k / WINDOW;
    // The window's positions (for its box) and this step's.
    track.ensure(
        ((w + 1) * WINDOW).max(k + 1),
        params.collision_step,
        position,
    );
    let p = track.positions[k];
    let swept = params.swept_collision_check && k > 0;
    let prev = if swept { track.positions[k - 1] } else { p };
    let no = s.n_others;
    let fast = params.batched_stepping;
    for (j, shape) in s.others[k * no..(k + 1) * no].iter().enumerate() {
        if shape_hit(shape, prev, p, swept, fast) {
            counters.collision_checks += j as u32 + 1;
            return Some(s.other_kind[j]);
        }
    }
    counters.collision_checks += no as u32;
    let nc = s.n_circles;
    if nc == 0 {
        return None;
    }
    let near = track.circles_near(s, w);
    let hit = if params.batched_stepping {
        first_circle_hit(s, k, near, prev, p, swept)
    } else {
        first_circle_hit_scalar(s, k, near, prev, p, swept)
    };
    if let Some(i) = hit {
        counters.collision_checks += i as u32 + 1;
        return Some(s.circle_kind[near[i] as usize]);
    }
    counters.collision_checks += near.len() as u32;
    None
}

/// Circles tested together by [`first_circle_hit`].
const LANES: usize = 4;

/// The first of the `near` circles (index into `near`) that the robot hits at step `k`
/// (from `prev` to `p` when `swept`, else at `p`), one circle at a time (the baseline).
#[inline(always)]
fn first_circle_hit_scalar(
    s: &Samples<'_>,
    k: usize,
    near: &[u16],
    prev: DVec2,
    p: DVec2,
    swept: bool,
) -> Option<usize> {
    let nc = s.n_circles;
    let row = &s.circles[k * nc..(k + 1) * nc];
    if swept {
        let row_prev = &s.circles[(k - 1) * nc..k * nc];
        for (i, &j) in near.iter().enumerate() {
            let c = row[j as usize];
            // Relative motion from a to b against a circle at the origin.
            let b = p - c.center;
            let a = prev - row_prev[j as usize].center;
            if segment_meets_circle(a, b - a, c.radius_sq) {
                return Some(i);
            }
        }
    } else {
        for (i, &j) in near.iter().enumerate() {
            let c = row[j as usize];
            if (p - c.center).length_squared() < c.radius_sq {
                return Some(i);
            }
        }
    }
    None
}

/// [`first_circle_hit_scalar`] with [`LANES`] circles tested at a time, branch-free, from
/// the coordinate arrays: the same arithmetic, so the same verdict bit for bit.
#[inline(always)]
fn first_circle_hit(
    s: &Samples<'_>,
    k: usize,
    near: &[u16],
    prev: DVec2,
    p: DVec2,
    swept: bool,
) -> Option<usize> {
    let nc = s.n_circles;
    let (cx, cy, r2) = (
        &s.cx[k * nc..(k + 1) * nc],
        &s.cy[k * nc..(k + 1) * nc],
        &s.r2[k * nc..(k + 1) * nc],
    );
    // The previous step's centres (the current ones for the point check: then unused).
    let kp = if swept { k - 1 } else { k };
    let (px, py) = (&s.cx[kp * nc..(kp + 1) * nc], &s.cy[kp * nc..(kp + 1) * nc]);
    let lane = |j: usize| {
        let b = DVec2::new(p.x - cx[j], p.y - cy[j]);
        if swept {
            let a = DVec2::new(prev.x - px[j], prev.y - py[j]);
            segment_meets_circle_lane(a, b - a, r2[j])
        } else {
            b.length_squared() < r2[j]
        }
    };
    let mut chunks = near.chunks_exact(LANES);
    let mut base = 0;
    for c in &mut chunks {
        let hits: [bool; LANES] = core::array::from_fn(|l| lane(c[l] as usize));
        if hits.iter().any(|&h| h) {
            return hits.iter().position(|&h| h).map(|l| base + l);
        }
        base += LANES;
    }
    // The last few one at a time, with the early rejection of the scalar test (the same
    // verdict as the lane test: `lane_test_is_the_scalar_test`).
    let rest = chunks.remainder();
    rest.iter()
        .position(|&j| {
            let j = j as usize;
            let b = DVec2::new(p.x - cx[j], p.y - cy[j]);
            if swept {
                let a = DVec2::new(prev.x - px[j], prev.y - py[j]);
                segment_meets_circle(a, b - a, r2[j])
            } else {
                b.length_squared() < r2[j]
            }
        })
        .map(|l| base + l)
}

/// [`segment_meets_circle`] without branches (both tests computed, then combined), for
/// several circles at a time; the same verdict.
#[inline(always)]
fn segment_meets_circle_lane(a: DVec2, d: DVec2, radius_sq: f64) -> bool {
    let dd = d.length_squared();
    let mid = a + 0.5 * d;
    let far = mid.length_squared() >= 2.0 * (radius_sq + 0.25 * dd);
    let u = (-a.dot(d) / dd).clamp(0.0, 1.0);
    let u = if dd > 0.0 { u } else { 0.0 };
    !far & ((a + d * u).length_squared() < radius_sq)
}

/// Whether the segment from `a` along `d` comes strictly closer than `sqrt(radius_sq)` to
/// the origin (closest point of the segment, clamped to its ends).
#[inline(always)]
fn segment_meets_circle(a: DVec2, d: DVec2, radius_sq: f64) -> bool {
    let dd = d.length_squared();
    // Cheap rejection: the segment lies within |d|/2 of its midpoint, and
    // (r + h)^2 <= 2 (r^2 + h^2).
    let mid = a + 0.5 * d;
    if mid.length_squared() >= 2.0 * (radius_sq + 0.25 * dd) {
        return false;
    }
    let u = if dd > 0.0 {
        (-a.dot(d) / dd).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + d * u).length_squared() < radius_sq
}

/// Whether a non-circle shape (the shape at step `k`) is hit at a step: the point `p`, and
/// with `swept` the whole segment from `prev` to `p`, exactly (the shape is taken as it is
/// at step `k`, which is exact for the built-in ones: they do not move). With `fast`, a
/// swept step past a rectangle's box is rejected before the point test (that box reject
/// implies the point misses too: it lies in the segment's box).
#[inline(always)]
fn shape_hit(shape: &Shape, prev: DVec2, p: DVec2, swept: bool, fast: bool) -> bool {
    if let (true, true, Shape::Rect { rect, margin }) = (fast, swept, shape) {
        if box_rejects(prev, p, *rect, *margin) {
            return false;
        }
    }
    if shape.contains(p) {
        return true;
    }
    if !swept {
        return false;
    }
    match *shape {
        Shape::Empty => false,
        Shape::Circle { center, radius } => {
            segment_meets_circle(prev - center, p - prev, radius * radius)
        }
        Shape::Rect { rect, margin } => segment_meets_rounded_rect(prev, p, rect, margin),
        Shape::Capsule { a, b, radius } => segments_closer_than(prev, p, a, b, radius),
        // The allowed area is convex: the segment leaves it exactly when an end does.
        Shape::Outside { .. } => shape.contains(prev),
    }
}

/// Whether the segments `p0`-`p1` and `q0`-`q1` come strictly closer than `radius` (m):
/// they cross, or an end of one is closer than `radius` to the other (the distance of two
/// segments that do not cross is attained at an end of one of them).
#[inline]
fn segments_closer_than(p0: DVec2, p1: DVec2, q0: DVec2, q1: DVec2, radius: f64) -> bool {
    use crate::obstacle::closest_on_segment;
    let r2 = radius * radius;
    let near =
        |x: DVec2, a: DVec2, b: DVec2| (x - closest_on_segment(x, a, b)).length_squared() < r2;
    if near(p0, q0, q1) || near(p1, q0, q1) || near(q0, p0, p1) || near(q1, p0, p1) {
        return true;
    }
    // Proper crossing: the ends of each lie strictly on both sides of the other.
    let cross = |o: DVec2, a: DVec2, b: DVec2| (a - o).perp_dot(b - o);
    let (d1, d2) = (cross(q0, q1, p0), cross(q0, q1, p1));
    let (d3, d4) = (cross(p0, p1, q0), cross(p0, p1, q1));
    radius > 0.0 && d1 * d2 < 0.0 && d3 * d4 < 0.0
}

/// Slack of the bounding-box reject in [`segment_meets_rounded_rect`] (m): far above the
/// rounding of the exact test (about 1e-15 m on the field), so a rejected segment is one
/// the exact test rejects too.
const BOX_REJECT_SLACK: f64 = 1e-9;

/// Whether the segment from `a` to `b` meets the rectangle grown by `margin` with rounded
/// corners (the points closer than `margin` to `rect` or in it): it meets the rectangle
/// grown in x only, the one grown in y only, or a disc of radius `margin` at a corner.
/// A segment whose bounding box lies apart from the rectangle grown by `margin` (plus
/// [`BOX_REJECT_SLACK`]) misses it without the exact test (most steps: the defense areas
/// are far from most robots).
#[inline]
fn segment_meets_rounded_rect(a: DVec2, b: DVec2, rect: Rect, margin: f64) -> bool {
    !box_rejects(a, b, rect, margin) && segment_meets_rounded_rect_exact(a, b, rect, margin)
}

/// Whether the bounding box of the segment from `a` to `b` lies apart from the rectangle
/// grown by `margin` plus [`BOX_REJECT_SLACK`] (then neither the segment nor its ends meet
/// the rounded rectangle).
#[inline(always)]
fn box_rejects(a: DVec2, b: DVec2, rect: Rect, margin: f64) -> bool {
    let grow = DVec2::splat(margin + BOX_REJECT_SLACK);
    a.max(b).cmplt(rect.min - grow).any() || a.min(b).cmpgt(rect.max + grow).any()
}

/// The exact test of [`segment_meets_rounded_rect`], without the bounding-box reject.
#[inline]
fn segment_meets_rounded_rect_exact(a: DVec2, b: DVec2, rect: Rect, margin: f64) -> bool {
    let grow_x = DVec2::new(margin, 0.0);
    let grow_y = DVec2::new(0.0, margin);
    if segment_meets_box(a, b, rect.min - grow_x, rect.max + grow_x)
        || segment_meets_box(a, b, rect.min - grow_y, rect.max + grow_y)
    {
        return true;
    }
    let r2 = margin * margin;
    let d = b - a;
    [
        rect.min,
        rect.max,
        DVec2::new(rect.min.x, rect.max.y),
        DVec2::new(rect.max.x, rect.min.y),
    ]
    .iter()
    .any(|&corner| segment_meets_circle(a - corner, d, r2))
}

/// Whether the segment from `a` to `b` meets the closed box `[min, max]` (slab test: the
/// parameter intervals inside each pair of sides overlap within `[0, 1]`).
#[inline]
fn segment_meets_box(a: DVec2, b: DVec2, min: DVec2, max: DVec2) -> bool {
    let d = b - a;
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (a, d, lo, hi) in [(a.x, d.x, min.x, max.x), (a.y, d.y, min.y, max.y)] {
        if d == 0.0 {
            if a < lo || a > hi {
                return false;
            }
        } else {
            let (ta, tb) = ((lo - a) / d, (hi - a) / d);
            t0 = t0.max(ta.min(tb));
            t1 = t1.min(ta.max(tb));
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

/// Whether the obstacle of `kind` that `p` hits at step `k` (the nearest one, as the swept
/// check also counts near misses) has moved since step 0 by more than 1 cm.
pub(crate) fn obstacle_moving(s: &Samples<'_>, p: DVec2, k: usize, kind: ObstacleKind) -> bool {
    const AT_REST: f64 = 0.01;
    let mut best = f64::INFINITY;
    let mut moving = false;
    let no = s.n_others;
    for j in 0..no {
        if s.other_kind[j] != kind {
            continue;
        }
        let shape = s.others[k * no + j];
        let d = shape.signed_distance(p);
        if d < best {
            best = d;
            moving = shape != s.others[j];
        }
    }
    let nc = s.n_circles;
    for j in 0..nc {
        if s.circle_kind[j] != kind || !s.counts(j) {
            continue;
        }
        let center = s.center(k, j);
        let d = (p - center).length() - s.r2[k * nc + j].sqrt();
        if d < best {
            best = d;
            moving = (center - s.center(0, j)).length() > AT_REST;
        }
    }
    moving
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// The branch-free lane test gives the scalar test's verdict, and both agree with
        /// the distance of the segment computed here by dense sampling (away from the
        /// boundary, where sampling cannot decide).
        #[test]
        fn lane_test_is_the_scalar_test(
            ax in -3.0f64..3.0, ay in -3.0f64..3.0,
            dx in -1.0f64..1.0, dy in -1.0f64..1.0,
            r in 0.0f64..1.5, zero in proptest::bool::weighted(0.1),
        ) {
            let a = DVec2::new(ax, ay);
            let d = if zero { DVec2::ZERO } else { DVec2::new(dx, dy) };
            let r2 = r * r;
            let lane = segment_meets_circle_lane(a, d, r2);
            prop_assert_eq!(lane, segment_meets_circle(a, d, r2));
            let dist = (0..=2000)
                .map(|i| (a + d * (i as f64 / 2000.0)).length())
                .fold(f64::INFINITY, f64::min);
            if dist < r - 1e-3 {
                prop_assert!(lane);
            } else if dist > r + 1e-3 {
                prop_assert!(!lane);
            }
        }

        /// The bounding-box reject keeps the exact test's verdict, also for segments that
        /// end within a hair of the grown rectangle, and both agree with the distance to
        /// the rectangle computed here by dense sampling of the segment (away from the
        /// boundary).
        #[test]
        fn box_reject_keeps_the_exact_verdict(
            ax in -3.0f64..3.0, ay in -3.0f64..3.0,
            dx in -1.5f64..1.5, dy in -1.5f64..1.5,
            margin in 0.0f64..0.5, touch in 0usize..5, hair in -1e-12f64..1e-12,
        ) {
            let rect = Rect { min: DVec2::new(-1.0, -0.5), max: DVec2::new(1.2, 0.7) };
            let a = DVec2::new(ax, ay);
            // Some segments end exactly on (or a hair off) a side of the grown rectangle.
            let mut b = a + DVec2::new(dx, dy);
            match touch {
                1 => b.x = rect.min.x - margin + hair,
                2 => b.x = rect.max.x + margin + hair,
                3 => b.y = rect.min.y - margin + hair,
                4 => b.y = rect.max.y + margin + hair,
                _ => {}
            }
            let fast = segment_meets_rounded_rect(a, b, rect, margin);
            prop_assert_eq!(fast, segment_meets_rounded_rect_exact(a, b, rect, margin));
            // The fast swept step's verdict is the point test's or the segment test's.
            let shape = Shape::Rect { rect, margin };
            prop_assert_eq!(
                shape_hit(&shape, a, b, true, true),
                shape_hit(&shape, a, b, true, false)
            );
            prop_assert_eq!(
                shape_hit(&shape, a, b, true, false),
                shape.contains(b) || fast
            );
            let dist = (0..=4000)
                .map(|i| {
                    let p = a + (b - a) * (i as f64 / 4000.0);
                    let q = p.clamp(rect.min, rect.max);
                    (p - q).length()
                })
                .fold(f64::INFINITY, f64::min);
            if dist < margin - 2e-3 {
                prop_assert!(fast);
            } else if dist > margin + 2e-3 {
                prop_assert!(!fast);
            }
        }
    }
}

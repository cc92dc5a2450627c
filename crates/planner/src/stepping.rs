//! Collision stepping (section 2.3): whether a trajectory collides at one collision step,
//! with the point check of the paper or the swept check (ours, default) that tests the
//! motion since the previous step.

use crate::obstacle::{ObstacleKind, Shape};
use crate::obstacle_samples::{SampledObstacles, WINDOW};
use crate::{PlanCounters, PlannerParams};
use glam::DVec2;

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
    fn circles_near(&mut self, s: &SampledObstacles, w: usize) -> &[u16] {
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
/// at step `k`; without it only the point.
pub(crate) fn collision_at_step(
    params: &PlannerParams,
    s: &SampledObstacles,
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
    for (j, shape) in s.others[k * no..(k + 1) * no].iter().enumerate() {
        if shape_hit(shape, prev, p, swept) {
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
    let row = &s.circles[k * nc..(k + 1) * nc];
    if swept {
        let row_prev = &s.circles[(k - 1) * nc..k * nc];
        for (i, &j) in near.iter().enumerate() {
            let c = row[j as usize];
            // Relative motion from a to b against a circle at the origin.
            let b = p - c.center;
            let a = prev - row_prev[j as usize].center;
            if segment_meets_circle(a, b - a, c.radius_sq) {
                counters.collision_checks += i as u32 + 1;
                return Some(s.circle_kind[j as usize]);
            }
        }
    } else {
        for (i, &j) in near.iter().enumerate() {
            let c = row[j as usize];
            if (p - c.center).length_squared() < c.radius_sq {
                counters.collision_checks += i as u32 + 1;
                return Some(s.circle_kind[j as usize]);
            }
        }
    }
    counters.collision_checks += near.len() as u32;
    None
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

/// Whether a non-circle shape is hit at a step: the point `p`, and with `swept` the segment
/// from `prev` to `p`.
#[inline(always)]
fn shape_hit(shape: &Shape, prev: DVec2, p: DVec2, swept: bool) -> bool {
    shape.contains(p) || (swept && shape.contains(0.5 * (p + prev)))
}

/// Whether the obstacle of `kind` that `p` hits at step `k` (the nearest one, as the swept
/// check also counts near misses) has moved since step 0 by more than 1 cm.
pub(crate) fn obstacle_moving(
    s: &SampledObstacles,
    p: DVec2,
    k: usize,
    kind: ObstacleKind,
) -> bool {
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
        if s.circle_kind[j] != kind {
            continue;
        }
        let c = s.circles[k * nc + j];
        let d = (p - c.center).length() - c.radius_sq.sqrt();
        if d < best {
            best = d;
            moving = (c.center - s.circles[j].center).length() > AT_REST;
        }
    }
    moving
}

//! Obstacles sampled once per call at the collision steps `t = 0, dt, 2 dt, ...` up to the
//! lookahead (section 2.3), and the culling of circles per window of steps by bounding
//! boxes, so that collision stepping reads plain numbers and tests only the circles near
//! the candidate.

use crate::obstacle::{ObstacleEntry, ObstacleKind, ObstacleSet, Shape};
use crate::{PlanError, PlanRequest, PlannerParams, MAX_CIRCLE_OBSTACLES};
use glam::DVec2;

/// Steps per culling window.
pub(crate) const WINDOW: usize = 8;

/// A circle obstacle at one step: center (m) and squared radius (m^2).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Circle {
    pub(crate) center: DVec2,
    pub(crate) radius_sq: f64,
}

/// An axis-aligned bounding box (m).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Aabb {
    pub(crate) min: DVec2,
    pub(crate) max: DVec2,
}

impl Aabb {
    pub(crate) const EMPTY: Aabb = Aabb {
        min: DVec2::splat(f64::INFINITY),
        max: DVec2::splat(f64::NEG_INFINITY),
    };

    #[inline]
    pub(crate) fn add_point(&mut self, p: DVec2) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }

    /// Grows the box to contain the circle around `center` of `radius` (m).
    #[inline]
    fn add_circle(&mut self, center: DVec2, radius: f64) {
        self.add_point(center - DVec2::splat(radius));
        self.add_point(center + DVec2::splat(radius));
    }
}

/// The obstacles of one call at its collision steps (read-only while rating).
#[derive(Debug, Clone, Default)]
pub(crate) struct SampledObstacles {
    pub(crate) n_steps: usize,
    pub(crate) n_windows: usize,
    pub(crate) n_circles: usize,
    pub(crate) n_others: usize,
    /// `circles[k * n_circles + j]`: circle obstacle j at step k.
    pub(crate) circles: Vec<Circle>,
    /// The same circles as separate coordinate arrays, `cx[k * n_circles + j]` (the layout
    /// that collision stepping tests several circles at a time from).
    pub(crate) cx: Vec<f64>,
    pub(crate) cy: Vec<f64>,
    pub(crate) r2: Vec<f64>,
    pub(crate) circle_kind: Vec<ObstacleKind>,
    /// `circle_box[w * n_circles + j]`: its bounding box over the steps of window w (and the
    /// step before, which the swept check of the window's first step reaches back to).
    circle_box: Vec<Aabb>,
    /// The same boxes as separate coordinate arrays (for a branch-free culling loop).
    box_min_x: Vec<f64>,
    box_min_y: Vec<f64>,
    box_max_x: Vec<f64>,
    box_max_y: Vec<f64>,
    /// `others[k * n_others + j]`: any other obstacle j at step k.
    pub(crate) others: Vec<Shape>,
    pub(crate) other_kind: Vec<ObstacleKind>,
    /// How many obstacles the priority map left out of these samples.
    pub(crate) n_neglected: usize,
}

/// Whether the obstacle counts for the planning robot: not its own obstacle, not one of a
/// planner-controlled robot of lower priority (priority map, section 2.6), not a rule zone
/// that exempts it.
pub(crate) fn counts_for(req: &PlanRequest, e: &ObstacleEntry) -> bool {
    counts_with(req, e, true)
}

/// Whether the priority map makes the planning robot neglect the obstacle: one of our
/// planner-controlled robots of lower priority.
fn neglected_by_priority(req: &PlanRequest, e: &ObstacleEntry) -> bool {
    e.as_obstacle()
        .robot_tag()
        .is_some_and(|tag| tag.id != req.id && tag.priority.is_some_and(|p| p < req.priority))
}

/// Whether the robot starting at `start` (position, m, and velocity, m/s) could reach
/// obstacle `e` within the slow-down time ([`PlannerParams::slow_down_time`]): at some
/// collision step `t` up to it, the obstacle comes within `amax t^2 / 2` of where the
/// robot would be coasting, `pos + vel t`. A robot of lower priority that close cannot be
/// expected to get out of the way; the priority map does not neglect it.
fn within_reach(
    params: &PlannerParams,
    req: &PlanRequest,
    (pos, vel): (DVec2, DVec2),
    e: &ObstacleEntry,
) -> bool {
    let dt = params.collision_step;
    let steps = (params.slow_down_time / dt + 1e-9).floor().clamp(0.0, 1e3) as usize;
    (0..=steps).any(|k| {
        let t = k as f64 * dt;
        let reach = 0.5 * req.limits.amax * t * t;
        e.as_obstacle().shape_at(t).signed_distance(pos + vel * t) <= reach
    })
}

/// [`counts_for`], with the priority map applied (`neglect`) or not (every robot counts).
fn counts_with(req: &PlanRequest, e: &ObstacleEntry, neglect: bool) -> bool {
    if e.as_obstacle().exempts(req.id) {
        return false;
    }
    if let Some(tag) = e.as_obstacle().robot_tag() {
        if tag.id == req.id || (neglect && neglected_by_priority(req, e)) {
            return false;
        }
    }
    true
}

/// Whether the obstacle is always a circle (stepped by the fast circle path).
fn is_circle(e: &ObstacleEntry) -> bool {
    matches!(
        e,
        ObstacleEntry::Circle(_)
            | ObstacleEntry::BallRestriction(_)
            | ObstacleEntry::OwnRobot(_)
            | ObstacleEntry::Opponent(_)
            | ObstacleEntry::Ball(_)
    )
}

impl SampledObstacles {
    /// Number of collision steps of a call: `t = 0, dt, ...` up to the lookahead.
    pub(crate) fn steps_of(params: &PlannerParams) -> usize {
        (params.collision_lookahead / params.collision_step + 1e-9).floor() as usize + 1
    }

    /// Samples the obstacles that count for `req` (priority map) at every step. A robot of
    /// lower priority counts all the same when the planning robot, starting from `start`
    /// (position, m, and velocity, m/s), could reach it within the slow-down time
    /// ([`within_reach`]): it has no time left to get out of the way.
    ///
    /// Errors: more than [`MAX_CIRCLE_OBSTACLES`] circle obstacles count for the robot.
    pub(crate) fn sample(
        &mut self,
        params: &PlannerParams,
        req: &PlanRequest,
        obstacles: &ObstacleSet,
        start: (DVec2, DVec2),
    ) -> Result<(), PlanError> {
        self.sample_with(params, req, obstacles, Some(start))
    }

    /// Samples every obstacle that counts for `req` without the priority map: the robots
    /// it neglects for the choice of path count again (for the safety verdict).
    pub(crate) fn sample_all_robots(
        &mut self,
        params: &PlannerParams,
        req: &PlanRequest,
        obstacles: &ObstacleSet,
    ) -> Result<(), PlanError> {
        self.sample_with(params, req, obstacles, None)
    }

    /// `neglect`: the planning robot's start when the priority map applies.
    fn sample_with(
        &mut self,
        params: &PlannerParams,
        req: &PlanRequest,
        obstacles: &ObstacleSet,
        neglect: Option<(DVec2, DVec2)>,
    ) -> Result<(), PlanError> {
        let neglects = |e: &ObstacleEntry| match neglect {
            Some(start) => neglected_by_priority(req, e) && !within_reach(params, req, start, e),
            None => false,
        };
        let counts_for =
            |req: &PlanRequest, e: &ObstacleEntry| counts_with(req, e, false) && !neglects(e);
        self.n_neglected = obstacles.entries().iter().filter(|e| neglects(e)).count();
        let n_steps = Self::steps_of(params);
        let n_windows = n_steps.div_ceil(WINDOW);
        self.n_steps = n_steps;
        self.n_windows = n_windows;
        self.circles.clear();
        self.circle_kind.clear();
        self.circle_box.clear();
        self.others.clear();
        self.other_kind.clear();
        for e in obstacles.entries().iter().filter(|e| counts_for(req, e)) {
            if is_circle(e) {
                self.circle_kind.push(e.as_obstacle().kind());
            } else {
                self.other_kind.push(e.as_obstacle().kind());
            }
        }
        if self.circle_kind.len() > MAX_CIRCLE_OBSTACLES {
            let count = self.circle_kind.len();
            self.circle_kind.clear();
            self.other_kind.clear();
            self.n_circles = 0;
            self.n_others = 0;
            return Err(PlanError::TooManyObstacles {
                count,
                max: MAX_CIRCLE_OBSTACLES,
            });
        }
        self.n_circles = self.circle_kind.len();
        self.n_others = self.other_kind.len();
        self.circles
            .resize(n_steps * self.n_circles, Circle::default());
        self.circle_box
            .resize(n_windows * self.n_circles, Aabb::EMPTY);
        self.others.resize(n_steps * self.n_others, Shape::Empty);
        // The team's samples when it took them, else every obstacle asked here.
        let shared = if params.batched_stepping {
            obstacles.step_samples(params.collision_step, n_steps)
        } else {
            None
        };
        let n_all = obstacles.len();
        let dt = params.collision_step;
        for v in [&mut self.cx, &mut self.cy, &mut self.r2] {
            v.clear();
            v.resize(n_steps * self.n_circles, 0.0);
        }
        let (mut circle, mut other) = (0usize, 0usize);
        let counted = obstacles.entries().iter().enumerate();
        for (idx, e) in counted.filter(|(_, e)| counts_for(req, e)) {
            let (j, no, circ) = (other, self.n_others, is_circle(e));
            if circ {
                circle += 1;
            } else {
                other += 1;
            }
            let mut put = |k: usize, shape: Shape| {
                if circ {
                    self.put_circle(k, circle - 1, shape);
                } else {
                    self.others[k * no + j] = shape;
                }
            };
            match shared {
                Some(sh) => (0..n_steps).for_each(|k| put(k, sh[k * n_all + idx])),
                // The same shapes, evaluated only until the obstacle rests (the fast path).
                None if params.batched_stepping => e.shapes_at_steps(dt, n_steps, put),
                None => (0..n_steps).for_each(|k| put(k, e.shape_at(k as f64 * dt))),
            }
        }
        self.box_min_x.clear();
        self.box_min_y.clear();
        self.box_max_x.clear();
        self.box_max_y.clear();
        for b in &self.circle_box {
            self.box_min_x.push(b.min.x);
            self.box_min_y.push(b.min.y);
            self.box_max_x.push(b.max.x);
            self.box_max_y.push(b.max.y);
        }
        Ok(())
    }

    /// Circle obstacle number `j` at step `k` is `shape` (a circle), in both layouts and in
    /// its box per window.
    #[inline]
    fn put_circle(&mut self, k: usize, j: usize, shape: Shape) {
        let nc = self.n_circles;
        let (center, radius) = match shape {
            Shape::Circle { center, radius } => (center, radius),
            _ => (DVec2::ZERO, 0.0),
        };
        let c = Circle {
            center,
            radius_sq: radius * radius,
        };
        self.circles[k * nc + j] = c;
        (self.cx[k * nc + j], self.cy[k * nc + j]) = (center.x, center.y);
        self.r2[k * nc + j] = c.radius_sq;
        self.circle_box[(k / WINDOW) * nc + j].add_circle(center, radius);
        // The swept check of a window's first step reaches back one step.
        if (k + 1) % WINDOW == 0 && (k + 1) / WINDOW < self.n_windows {
            self.circle_box[((k + 1) / WINDOW) * nc + j].add_circle(center, radius);
        }
    }

    /// Culling: writes to `out` the indices of the circles whose box over window `w` meets
    /// the box of `positions` (the track's positions there and at the step before); returns
    /// how many.
    pub(crate) fn circles_near(&self, positions: &[DVec2], w: usize, out: &mut [u16]) -> usize {
        let nc = self.n_circles;
        let mut bb = Aabb::EMPTY;
        for p in positions {
            bb.add_point(*p);
        }
        let base = w * nc;
        let (ax, ay) = (
            &self.box_min_x[base..base + nc],
            &self.box_min_y[base..base + nc],
        );
        let (bx, by) = (
            &self.box_max_x[base..base + nc],
            &self.box_max_y[base..base + nc],
        );
        // Branch-free compaction: every index is written, the count moves on the near ones
        // (`out[n]` exists: `n <= j < nc`).
        let mut n = 0usize;
        for j in 0..nc {
            let near = (ax[j] <= bb.max.x)
                & (bb.min.x <= bx[j])
                & (ay[j] <= bb.max.y)
                & (bb.min.y <= by[j]);
            out[n] = j as u16;
            n += near as usize;
        }
        n
    }
}

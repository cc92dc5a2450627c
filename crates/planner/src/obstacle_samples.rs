//! Obstacles sampled once per call at the collision steps `t = 0, dt, 2 dt, ...` up to the
//! lookahead (section 2.3), and the culling of circles per window of steps by bounding
//! boxes, so that collision stepping reads plain numbers and tests only the circles near
//! the candidate. The circles live in coordinate arrays ([`CircleSoa`]): the robot's own,
//! or in a team call the team's, sampled once by [`ObstacleSet::sample_steps`] and read
//! through the robot's mask ([`Samples`]).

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

/// Circle obstacles at the collision steps as separate coordinate arrays (the layout that
/// collision stepping tests several circles at a time from), `cx[k * n_circles + j]` for
/// circle j at step k, with each circle's bounding box per window of steps.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct CircleSoa {
    pub(crate) n_circles: usize,
    pub(crate) cx: Vec<f64>,
    pub(crate) cy: Vec<f64>,
    /// Squared radii (m^2).
    pub(crate) r2: Vec<f64>,
    pub(crate) kind: Vec<ObstacleKind>,
    /// `box_*[w * n_circles + j]`: the box of circle j over the steps of window w (and the
    /// step before, which the swept check of the window's first step reaches back to).
    box_min_x: Vec<f64>,
    box_min_y: Vec<f64>,
    box_max_x: Vec<f64>,
    box_max_y: Vec<f64>,
}

impl CircleSoa {
    /// Room for `n_circles` circles at `n_steps` steps, every box empty (allocates only to
    /// grow). The kinds are left to the caller.
    pub(crate) fn reset(&mut self, n_steps: usize, n_windows: usize, n_circles: usize) {
        self.n_circles = n_circles;
        for v in [&mut self.cx, &mut self.cy, &mut self.r2] {
            v.clear();
            v.resize(n_steps * n_circles, 0.0);
        }
        for (v, x) in [
            (&mut self.box_min_x, f64::INFINITY),
            (&mut self.box_min_y, f64::INFINITY),
            (&mut self.box_max_x, f64::NEG_INFINITY),
            (&mut self.box_max_y, f64::NEG_INFINITY),
        ] {
            v.clear();
            v.resize(n_windows * n_circles, x);
        }
    }

    /// Empties the boxes of circle `j` (before it is put again at every step).
    pub(crate) fn reset_boxes_of(&mut self, n_windows: usize, j: usize) {
        let nc = self.n_circles;
        for w in 0..n_windows {
            self.box_min_x[w * nc + j] = f64::INFINITY;
            self.box_min_y[w * nc + j] = f64::INFINITY;
            self.box_max_x[w * nc + j] = f64::NEG_INFINITY;
            self.box_max_y[w * nc + j] = f64::NEG_INFINITY;
        }
    }

    /// Grows box `i` to contain the circle around `center` of `radius` (m).
    #[inline]
    fn add_to_box(&mut self, i: usize, center: DVec2, radius: f64) {
        let mut b = Aabb {
            min: DVec2::new(self.box_min_x[i], self.box_min_y[i]),
            max: DVec2::new(self.box_max_x[i], self.box_max_y[i]),
        };
        b.add_circle(center, radius);
        (self.box_min_x[i], self.box_min_y[i]) = (b.min.x, b.min.y);
        (self.box_max_x[i], self.box_max_y[i]) = (b.max.x, b.max.y);
    }

    /// Circle `j` at step `k` is `shape` (a circle; anything else counts as an empty
    /// circle at the origin), in the arrays and in its box per window.
    #[inline]
    pub(crate) fn put(&mut self, n_windows: usize, k: usize, j: usize, shape: Shape) -> Circle {
        self.put_run(n_windows, k, k + 1, j, shape)
    }

    /// Circle `j` is `shape` at every step `k0 <= k < k1` (`k0 < k1`), as [`Self::put`]
    /// at each of them: each box the run reaches grows once (growing a box by the same
    /// circle again leaves it as it is).
    #[inline]
    pub(crate) fn put_run(
        &mut self,
        n_windows: usize,
        k0: usize,
        k1: usize,
        j: usize,
        shape: Shape,
    ) -> Circle {
        let nc = self.n_circles;
        let (center, radius) = match shape {
            Shape::Circle { center, radius } => (center, radius),
            _ => (DVec2::ZERO, 0.0),
        };
        let c = Circle {
            center,
            radius_sq: radius * radius,
        };
        for k in k0..k1 {
            (self.cx[k * nc + j], self.cy[k * nc + j]) = (center.x, center.y);
            self.r2[k * nc + j] = c.radius_sq;
        }
        for w in k0 / WINDOW..=(k1 - 1) / WINDOW {
            self.add_to_box(w * nc + j, center, radius);
        }
        // The swept check of a window's first step reaches back one step.
        if k1 % WINDOW == 0 && k1 / WINDOW < n_windows {
            self.add_to_box((k1 / WINDOW) * nc + j, center, radius);
        }
        c
    }

    /// Culling: writes to `out` the indices of the circles whose box over window `w` meets
    /// the box of `positions` (the track's positions there and at the step before) and
    /// that `mask` keeps (all without one); returns how many.
    pub(crate) fn circles_near(
        &self,
        positions: &[DVec2],
        w: usize,
        mask: Option<&[bool]>,
        out: &mut [u16],
    ) -> usize {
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
        let near = |j: usize| {
            (ax[j] <= bb.max.x) & (bb.min.x <= bx[j]) & (ay[j] <= bb.max.y) & (bb.min.y <= by[j])
        };
        // Branch-free compaction: every index is written, the count moves on the near ones
        // (`out[n]` exists: `n <= j < nc`).
        let mut n = 0usize;
        match mask {
            None => {
                for j in 0..nc {
                    out[n] = j as u16;
                    n += near(j) as usize;
                }
            }
            Some(m) => {
                for (j, &counts) in m[..nc].iter().enumerate() {
                    out[n] = j as u16;
                    n += (near(j) & counts) as usize;
                }
            }
        }
        n
    }
}

/// The obstacles of one call at its collision steps, owned by the robot's planner: the
/// non-circle shapes, and the circles either sampled here or (the fast paths in a team
/// call) read from the team's shared samples ([`ObstacleSet::sample_steps`]) through a
/// mask of the circles that count for the robot. Read through [`Samples`].
#[derive(Debug, Clone, Default)]
pub(crate) struct SampledObstacles {
    n_steps: usize,
    n_windows: usize,
    n_circles: usize,
    n_others: usize,
    /// `circles[k * n_circles + j]`: circle obstacle j at step k (sampled here only).
    circles: Vec<Circle>,
    /// The same circles as coordinate arrays (sampled here only).
    own: CircleSoa,
    /// The circles are the team's shared ones, `mask[j]` whether circle j counts here.
    shared: bool,
    mask: Vec<bool>,
    /// `others[k * n_others + j]`: any other obstacle j at step k.
    others: Vec<Shape>,
    other_kind: Vec<ObstacleKind>,
    /// How many obstacles the priority map left out of these samples.
    pub(crate) n_neglected: usize,
}

/// What one call's rating reads: the obstacles at the collision steps, wherever the
/// circles live (read-only, `Copy`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Samples<'a> {
    pub(crate) n_steps: usize,
    pub(crate) n_windows: usize,
    pub(crate) n_circles: usize,
    pub(crate) n_others: usize,
    /// The circles as structs, `circles[k * n_circles + j]`: only when sampled per robot
    /// (the scalar baseline reads these); empty otherwise.
    pub(crate) circles: &'a [Circle],
    /// The circles as coordinate arrays, and their boxes.
    pub(crate) soa: &'a CircleSoa,
    pub(crate) cx: &'a [f64],
    pub(crate) cy: &'a [f64],
    pub(crate) r2: &'a [f64],
    pub(crate) circle_kind: &'a [ObstacleKind],
    /// Which circles count for the robot (`None`: all).
    pub(crate) mask: Option<&'a [bool]>,
    pub(crate) others: &'a [Shape],
    pub(crate) other_kind: &'a [ObstacleKind],
}

impl Samples<'_> {
    /// Whether circle `j` counts for the planning robot.
    #[inline(always)]
    pub(crate) fn counts(&self, j: usize) -> bool {
        self.mask.is_none_or(|m| m[j])
    }

    /// Center of circle `j` at step `k` (m).
    #[inline(always)]
    pub(crate) fn center(&self, k: usize, j: usize) -> DVec2 {
        let i = k * self.n_circles + j;
        DVec2::new(self.cx[i], self.cy[i])
    }

    /// Culling ([`CircleSoa::circles_near`]) with the robot's mask.
    #[inline]
    pub(crate) fn circles_near(&self, positions: &[DVec2], w: usize, out: &mut [u16]) -> usize {
        self.soa.circles_near(positions, w, self.mask, out)
    }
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
pub(crate) fn is_circle(e: &ObstacleEntry) -> bool {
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

    /// Samples the obstacles that count for `req` (priority map) at every step. With the
    /// fast paths and the team's shared samples, only the mask of the circles that count
    /// and the other shapes are taken here. A robot of lower priority counts all the same
    /// when the planning robot, starting from `start` (position, m, and velocity, m/s),
    /// could reach it within the slow-down time ([`within_reach`]): it has no time left to
    /// get out of the way.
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
    /// it neglects for the choice of path count again (for the safety verdict); with the
    /// team's shared samples, a second mask over the same circles that keeps every robot
    /// but the planning one.
    ///
    /// Errors: as [`Self::sample`].
    pub(crate) fn sample_all_robots(
        &mut self,
        params: &PlannerParams,
        req: &PlanRequest,
        obstacles: &ObstacleSet,
    ) -> Result<(), PlanError> {
        self.sample_with(params, req, obstacles, None)
    }

    /// `neglect`: the planning robot's start when the priority map applies. Without a
    /// robot of lower priority in `obstacles`, both masks and samples are those of
    /// [`counts_for`].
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
        self.own.kind.clear();
        self.mask.clear();
        self.others.clear();
        self.other_kind.clear();
        let mut counting = 0usize;
        for e in obstacles.entries().iter() {
            let counts = counts_for(req, e);
            if is_circle(e) {
                self.mask.push(counts);
                if counts {
                    counting += 1;
                    self.own.kind.push(e.as_obstacle().kind());
                }
            } else if counts {
                self.other_kind.push(e.as_obstacle().kind());
            }
        }
        if counting > MAX_CIRCLE_OBSTACLES {
            self.own.kind.clear();
            self.other_kind.clear();
            self.mask.clear();
            self.n_circles = 0;
            self.n_others = 0;
            self.shared = false;
            return Err(PlanError::TooManyObstacles {
                count: counting,
                max: MAX_CIRCLE_OBSTACLES,
            });
        }
        self.n_others = self.other_kind.len();
        self.others.resize(n_steps * self.n_others, Shape::Empty);
        // The team's samples when it took them, else every obstacle asked here.
        let shared = if params.batched_stepping {
            obstacles.step_samples(params.collision_step, n_steps)
        } else {
            None
        };
        let shared_circles = if params.batched_stepping {
            obstacles.step_circles(params.collision_step, n_steps)
        } else {
            None
        };
        self.shared = shared_circles.is_some_and(|c| c.n_circles <= MAX_CIRCLE_OBSTACLES);
        self.n_circles = if self.shared {
            self.mask.len()
        } else {
            self.own.kind.len()
        };
        if self.shared {
            // Nothing of its own (a view without the shared samples sees no circles).
            self.own.reset(0, 0, 0);
        } else {
            self.mask.clear();
            self.own.reset(n_steps, n_windows, self.n_circles);
            if !params.batched_stepping {
                self.circles
                    .resize(n_steps * self.n_circles, Circle::default());
            }
        }
        let n_all = obstacles.len();
        let dt = params.collision_step;
        let (mut circle, mut other) = (0usize, 0usize);
        let counted = obstacles.entries().iter().enumerate();
        for (idx, e) in counted.filter(|(_, e)| counts_for(req, e)) {
            let (j, no, circ) = (other, self.n_others, is_circle(e));
            if circ {
                circle += 1;
                if self.shared {
                    continue;
                }
            } else {
                other += 1;
            }
            let nc = self.n_circles;
            let batched = params.batched_stepping;
            let mut put = |k0: usize, k1: usize, shape: Shape| {
                if circ {
                    let c = self.own.put_run(n_windows, k0, k1, circle - 1, shape);
                    // The structs only for the scalar baseline.
                    if !batched {
                        self.circles[k0 * nc + circle - 1..]
                            .iter_mut()
                            .step_by(nc)
                            .take(k1 - k0)
                            .for_each(|x| *x = c);
                    }
                } else {
                    for k in k0..k1 {
                        self.others[k * no + j] = shape;
                    }
                }
            };
            match shared {
                Some(sh) => (0..n_steps).for_each(|k| put(k, k + 1, sh[k * n_all + idx])),
                // The same shapes, evaluated only until the obstacle rests (the fast path).
                None if batched => e.shape_runs_at_steps(dt, n_steps, put),
                None => (0..n_steps).for_each(|k| put(k, k + 1, e.shape_at(k as f64 * dt))),
            }
        }
        Ok(())
    }

    /// The samples of the last [`Self::sample`], its circles from `obstacles` (the set it
    /// sampled) when they are the team's shared ones.
    pub(crate) fn view<'a>(&'a self, obstacles: &'a ObstacleSet) -> Samples<'a> {
        let shared = if self.shared {
            obstacles.step_circles_any()
        } else {
            None
        };
        let (soa, circles, mask) = match shared {
            Some(c) => (c, &[][..], Some(&self.mask[..])),
            None => (&self.own, &self.circles[..], None),
        };
        Samples {
            n_steps: self.n_steps,
            n_windows: self.n_windows,
            n_circles: soa.n_circles,
            n_others: self.n_others,
            circles,
            soa,
            cx: &soa.cx,
            cy: &soa.cy,
            r2: &soa.r2,
            circle_kind: &soa.kind,
            mask,
            others: &self.others,
            other_kind: &self.other_kind,
        }
    }
}

#[cfg(test)]
mod tests;

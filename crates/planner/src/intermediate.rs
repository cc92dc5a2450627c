//! Intermediate destinations (section 2.4): where they lie (systematic rings of figure 2,
//! or random), and the switch times along the trajectory to one of them, each giving a
//! two-part candidate rated by [`Rater::rate_switch`].

use crate::rating::{RatedCandidate, Rater};
use crate::{CandidateKind, PlanError, PlannerParams, Sampling};
use glam::DVec2;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use sslplan_trajectory::{Request2d, Traj2d, TrajError, LANES};

/// Tolerance of the pruning comparison (s).
pub(crate) const PRUNE_EPS: f64 = 1e-9;

/// The systematic intermediate destination number `i` (figure 2): rings of distances times
/// angles `0, +step, -step, +2 step, ...` relative to the direction to the destination.
pub(crate) fn systematic_destination(
    p: &PlannerParams,
    i: usize,
    start: DVec2,
    dir: DVec2,
) -> DVec2 {
    let na = p.num_angles.max(1) as usize;
    let ia = i % na;
    let id = i / na;
    let m = ia.div_ceil(2) as f64;
    let sign = if ia % 2 == 1 { 1.0 } else { -1.0 };
    let angle = sign * m * p.angle_step;
    let dist = p.distance_offset + id as f64 * p.distance_step;
    start + DVec2::from_angle(angle).rotate(dir) * dist
}

/// A random intermediate destination ([`Sampling::Random`]): uniform in area over the ring
/// between `distance_offset` and the largest ring's distance around `start`. The radius is
/// `sqrt` of a uniform draw between the squared radii, the angle uniform.
pub(crate) fn random_destination(p: &PlannerParams, rng: &mut ChaCha8Rng, start: DVec2) -> DVec2 {
    let r_min = p.distance_offset;
    let r_max = p.distance_offset + (p.num_distances.max(1) - 1) as f64 * p.distance_step;
    let angle: f64 = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
    let r2: f64 = rng.random_range(r_min * r_min..=r_max * r_max);
    start + DVec2::from_angle(angle) * r2.sqrt()
}

/// The intermediate destination number `i` of this call.
pub(crate) fn intermediate_destination(
    p: &PlannerParams,
    i: usize,
    rng: &mut ChaCha8Rng,
    start: DVec2,
    dir: DVec2,
) -> DVec2 {
    match p.sampling {
        Sampling::Systematic => systematic_destination(p, i, start, dir),
        Sampling::Random => random_destination(p, rng, start),
    }
}

/// Up to [`LANES`] intermediate destinations of a call and their first trajectories,
/// generated together ([`first_trajectories`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct FirstBatch {
    pub(crate) points: [DVec2; LANES],
    pub(crate) firsts: [Result<Traj2d, TrajError>; LANES],
    /// Entries `next..len` are still to be rated.
    pub(crate) len: usize,
    pub(crate) next: usize,
}

impl Default for FirstBatch {
    fn default() -> Self {
        FirstBatch {
            points: [DVec2::ZERO; LANES],
            firsts: [Err(TrajError::InvalidLimit {
                name: "vmax",
                value: 0.0,
            }); LANES],
            len: 0,
            next: 0,
        }
    }
}

/// Fills `batch` with the intermediate destinations `points` (at most [`LANES`]) and the
/// first trajectories to them from `s0` with velocity `v0` under `limits`, all generated
/// together by [`Traj2d::new_batch`] (each bit for bit what [`Traj2d::new`] gives).
pub(crate) fn first_trajectories(
    batch: &mut FirstBatch,
    points: &[DVec2],
    s0: DVec2,
    v0: DVec2,
    limits: sslplan_trajectory::Limits,
) {
    let n = points.len().min(LANES);
    let requests: [Request2d; LANES] = core::array::from_fn(|l| Request2d {
        s0,
        v0,
        s1: points.get(l).copied().unwrap_or(s0),
        limits,
    });
    batch.points[..n].copy_from_slice(&points[..n]);
    Traj2d::new_batch(&requests[..n], &mut batch.firsts[..n]);
    batch.len = n;
    batch.next = 0;
}

/// The first switch time of a grid of `switch_step`: `switch_step`, or on the grid through
/// `anchor` (the previous switch time as seen from now) when there is one.
fn first_switch_time(switch_step: f64, anchor: Option<f64>) -> f64 {
    match anchor {
        Some(a) if a.is_finite() && a > 0.0 => {
            let o = a - (a / switch_step).floor() * switch_step;
            if o < 1e-6 {
                switch_step
            } else {
                o
            }
        }
        _ => switch_step,
    }
}

/// How the switch times along one intermediate destination are stepped.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SwitchGrid {
    /// Step between switch times (s).
    pub(crate) step: f64,
    /// The previous switch time as seen from now, which the grid runs through.
    pub(crate) anchor: Option<f64>,
    /// Stop at the first collision-free combination (new destinations), or rate the whole
    /// grid (the previous destination, so that the continuation of the previous plan is
    /// always among its candidates).
    pub(crate) stop_at_free: bool,
    pub(crate) kind: CandidateKind,
}

impl Rater<'_> {
    /// Whether the call's cap on generated trajectories leaves room for `n` more; marks the
    /// cap as hit otherwise.
    #[inline]
    pub(crate) fn work_left_for(&mut self, n: u32) -> bool {
        let left = self.counters.trajectories_generated.saturating_add(n)
            <= self.params.max_trajectories_per_call;
        if !left {
            self.counters.work_cap_hit = true;
        }
        left
    }

    /// Section 2.4: steps the switch time along the trajectory to `intermediate` on `grid`
    /// and rates each combination. Candidates that cannot get below `to_beat(best)` are
    /// pruned. Updates `best` when one is better.
    pub(crate) fn along_intermediate(
        &mut self,
        intermediate: DVec2,
        grid: SwitchGrid,
        best: &mut Option<RatedCandidate>,
        to_beat: &dyn Fn(&Option<RatedCandidate>) -> f64,
    ) -> Result<(), PlanError> {
        if !self.work_left_for(2) {
            return Ok(());
        }
        let first = Traj2d::new(self.start_pos, self.start_vel, intermediate, self.limits);
        self.along_first_trajectory(intermediate, first, grid, best, to_beat)
    }

    /// [`Self::along_intermediate`] with the first trajectory to `intermediate` already
    /// generated (`first`, as [`Traj2d::new`] gives it from the start state: generated in
    /// batches by [`first_trajectories`]).
    pub(crate) fn along_first_trajectory(
        &mut self,
        intermediate: DVec2,
        first: Result<Traj2d, TrajError>,
        grid: SwitchGrid,
        best: &mut Option<RatedCandidate>,
        to_beat: &dyn Fn(&Option<RatedCandidate>) -> f64,
    ) -> Result<(), PlanError> {
        if !self.work_left_for(2) {
            return Ok(());
        }
        let first = first?;
        self.counters.trajectories_generated += 1;
        let t1 = first.total_time();
        self.start_first_trajectory(first);
        let offset = first_switch_time(grid.step, grid.anchor);
        let mut j = 0usize;
        loop {
            let t_s = offset + j as f64 * grid.step;
            j += 1;
            if t_s > t1 + 1e-9 || j > crate::MAX_SWITCH_TIMES {
                break;
            }
            let to_beat = to_beat(best);
            if self.prune {
                // Every later switch time has a penalty of at least its switch time, so none
                // of them can be chosen, nor can a pending one (only rated before a later
                // candidate that is rated): the rest of this destination is pruned.
                if t_s - PRUNE_EPS >= to_beat {
                    break;
                }
                let (bound, known_colliding) = self.penalty_bound(&first, t_s, grid.kind);
                if bound - PRUNE_EPS >= to_beat {
                    self.counters.candidates_pruned += 1;
                    if grid.stop_at_free && !known_colliding {
                        self.scratch.pruned_switch_times.push(t_s);
                    }
                    continue;
                }
            }
            // A skipped earlier switch time that is collision-free ends this destination.
            if self.pruned_switch_time_free(&first, intermediate, grid.kind)? {
                return Ok(());
            }
            if !self.work_left_for(1) {
                return Ok(());
            }
            let r = self.rate_switch(&first, t_s, intermediate, grid.kind)?;
            if best.is_none_or(|b| r.compared_penalty < b.compared_penalty) {
                *best = Some(r);
            }
            if grid.stop_at_free && r.collision_free() {
                break;
            }
        }
        Ok(())
    }

    /// Makes `first` the current first trajectory: its steps are not known yet.
    fn start_first_trajectory(&mut self, first: Traj2d) {
        self.first = first;
        self.scratch.first.start(self.sampled.n_steps);
        for c in self.scratch.first_collisions.iter_mut() {
            *c = None;
        }
        self.scratch.scan = Default::default();
        self.scratch.pruned_switch_times.clear();
    }

    /// Rates the switch times pruned since the last rated one, in order, until one is
    /// collision-free (then `true`: stepping along this destination ends). Clears them.
    fn pruned_switch_time_free(
        &mut self,
        first: &Traj2d,
        intermediate: DVec2,
        kind: CandidateKind,
    ) -> Result<bool, PlanError> {
        let mut i = 0;
        while i < self.scratch.pruned_switch_times.len() {
            let t_p = self.scratch.pruned_switch_times[i];
            i += 1;
            if !self.work_left_for(1) {
                break;
            }
            let r = self.rate_switch(first, t_p, intermediate, kind)?;
            if r.collision_free() {
                self.scratch.pruned_switch_times.clear();
                return Ok(true);
            }
        }
        self.scratch.pruned_switch_times.clear();
        Ok(false)
    }
}

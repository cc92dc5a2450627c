//! Rating one candidate (sections 2.3, 2.6): stepping it for the front, intermediate and
//! back collisions, then its penalty ([`crate::penalty`]). The first trajectory's steps
//! before the switch time are stepped once and shared by every switch time of an
//! intermediate destination, the start step by every candidate of the call.

use crate::border::{excursion, BORDER_TOLERANCE};
use crate::bound::lower_bound_2d;
use crate::obstacle::ObstacleKind;
use crate::obstacle_samples::Samples;
use crate::penalty::{continuation_penalty, penalty_lower_bound, penalty_of, KnownBeforeSwitch};
use crate::stepping::{collision_at_step, obstacle_moving, StepTrack};
use crate::{
    CandidateKind, CollisionInfo, DebugCandidate, Penalty, PlanCounters, PlanError, PlannerParams,
};
use glam::DVec2;
use sslplan_trajectory::{Composed2d, Limits, Traj2d};
use sslplan_world::Rect;

/// What stepping the current first trajectory found so far (shared by its switch times).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct FirstTrajectoryScan {
    /// Steps `0..scanned` are known.
    pub(crate) scanned: usize,
    /// The first non-colliding step, once found.
    pub(crate) first_free: Option<usize>,
    /// The first colliding step after `first_free`.
    pub(crate) first_collision: Option<usize>,
}

/// Per-call scratch space.
#[derive(Debug, Clone, Default)]
pub(crate) struct Scratch {
    /// The candidate being rated.
    pub(crate) candidate: StepTrack,
    /// The current first trajectory.
    pub(crate) first: StepTrack,
    /// Collision of the current first trajectory's steps: `None` not stepped yet.
    pub(crate) first_collisions: Vec<Option<Option<ObstacleKind>>>,
    pub(crate) scan: FirstTrajectoryScan,
    /// The start step's collision, shared by all candidates of a call.
    pub(crate) start_collision: Option<Option<ObstacleKind>>,
    /// Switch times skipped by pruning, not yet known to be collision-free or not.
    pub(crate) pruned_switch_times: Vec<f64>,
}

impl Scratch {
    /// Sizes the buffers for the call's samples and forgets the previous call.
    pub(crate) fn prepare(&mut self, s: &Samples<'_>) {
        self.candidate.prepare(s.n_windows, s.n_circles, s.n_steps);
        self.first.prepare(s.n_windows, s.n_circles, s.n_steps);
        self.first_collisions.resize(s.n_steps, None);
        self.first_collisions.truncate(s.n_steps);
        self.start_collision = None;
        self.pruned_switch_times.clear();
        if self.pruned_switch_times.capacity() < 256 {
            self.pruned_switch_times.reserve(256);
        }
    }
}

/// A rated candidate (its trajectory is rebuilt from these for the chosen one only, which
/// saves copying trajectories around).
#[derive(Debug, Clone, Copy)]
pub(crate) struct RatedCandidate {
    pub(crate) t_switch: f64,
    /// What candidates are compared by: the penalty, except for continuations of the
    /// previous plan with a graced collision ([`continuation_penalty`]).
    pub(crate) compared_penalty: f64,
    pub(crate) kind: CandidateKind,
    pub(crate) intermediate: Option<DVec2>,
    pub(crate) penalty: Penalty,
    pub(crate) collision: CollisionInfo,
}

impl RatedCandidate {
    #[inline]
    pub(crate) fn collision_free(&self) -> bool {
        self.penalty.collision == 0.0
    }
}

/// Everything one call's search needs while rating candidates.
pub(crate) struct Rater<'a> {
    pub(crate) params: &'a PlannerParams,
    pub(crate) sampled: &'a Samples<'a>,
    pub(crate) scratch: &'a mut Scratch,
    pub(crate) debug: Option<&'a mut Vec<DebugCandidate>>,
    pub(crate) dest: DVec2,
    pub(crate) limits: Limits,
    pub(crate) start_pos: DVec2,
    pub(crate) start_vel: DVec2,
    /// The current first trajectory (of the intermediate destination being stepped).
    pub(crate) first: Traj2d,
    /// Pruning allowed (off while the debug record is on).
    pub(crate) prune: bool,
    /// The lower bound is valid (start speed within the limit).
    pub(crate) bound_valid: bool,
    /// No obstacle comes near the destination at any step, so no candidate has a back
    /// collision.
    pub(crate) dest_clear: bool,
    /// Where the continuation's grace starts ([`crate::penalty::grace_start`]).
    pub(crate) grace_start: f64,
    /// The area the field border obstacles allow, and how far the start lies outside it
    /// (m): a candidate leaving it further gets the border penalty ([`crate::border`]).
    pub(crate) border: Option<(Rect, f64)>,
    pub(crate) counters: PlanCounters,
}

/// The collision runs of one candidate, as step indices.
struct CollisionRuns {
    /// The last step stepped (at the lookahead or the candidate's end).
    last: usize,
    /// First step of the back collision (`last + 1` when none).
    back_start: usize,
    /// First step after the front collision.
    first_free: usize,
    front_kind: Option<ObstacleKind>,
    /// Kind at `back_start` (the earliest step of the back collision).
    back_kind: Option<ObstacleKind>,
    first_collision: Option<(usize, ObstacleKind)>,
}

impl Rater<'_> {
    /// Collision at step `k` of the candidate `traj`; steps before `prefix_steps` lie on
    /// the current first trajectory and use its cached results.
    #[inline]
    fn collision_at(
        &mut self,
        traj: &Composed2d,
        k: usize,
        prefix_steps: usize,
    ) -> Option<ObstacleKind> {
        if k < prefix_steps || k == 0 {
            return self.first_trajectory_collision_at(k);
        }
        collision_at_step(
            self.params,
            self.sampled,
            &mut self.scratch.candidate,
            &|t| traj.position(t),
            &mut self.counters,
            k,
        )
    }

    /// Collision at step `k` of the current first trajectory (cached); step 0 is the start,
    /// the same for every candidate.
    #[inline]
    fn first_trajectory_collision_at(&mut self, k: usize) -> Option<ObstacleKind> {
        if k == 0 {
            if let Some(c) = self.scratch.start_collision {
                return c;
            }
            let start = self.start_pos;
            let n = self.scratch.first.n;
            self.scratch.first.start(self.sampled.n_steps);
            let c = collision_at_step(
                self.params,
                self.sampled,
                &mut self.scratch.first,
                &|_| start,
                &mut self.counters,
                0,
            );
            // The track held the start only for this; let it refill.
            self.scratch.first.start(n);
            self.scratch.start_collision = Some(c);
            return c;
        }
        if let Some(c) = self.scratch.first_collisions[k] {
            return c;
        }
        let first = self.first;
        let c = collision_at_step(
            self.params,
            self.sampled,
            &mut self.scratch.first,
            &|t| first.position(t),
            &mut self.counters,
            k,
        );
        self.scratch.first_collisions[k] = Some(c);
        c
    }

    /// Extends the scan of the first trajectory to the steps `0..steps` (until its first
    /// intermediate collision).
    fn scan_first_trajectory(&mut self, steps: usize) {
        let steps = steps.min(self.scratch.first.n);
        while self.scratch.scan.scanned < steps && self.scratch.scan.first_collision.is_none() {
            let k = self.scratch.scan.scanned;
            let c = self.first_trajectory_collision_at(k);
            let scan = &mut self.scratch.scan;
            match (c, scan.first_free) {
                (None, None) => scan.first_free = Some(k),
                (Some(_), Some(_)) => scan.first_collision = Some(k),
                _ => {}
            }
            scan.scanned = k + 1;
        }
    }

    /// Starts stepping `traj` over the steps `0..=last`, reusing the first trajectory's
    /// positions before the switch.
    fn start_candidate(&mut self, last: usize, prefix_steps: usize) {
        self.scratch.candidate.start(last + 1);
        let shared = prefix_steps
            .min(self.scratch.first.filled)
            .min(self.scratch.candidate.n);
        if shared > 0 {
            let (candidate, first) = (&mut self.scratch.candidate, &self.scratch.first);
            candidate.positions[..shared].copy_from_slice(&first.positions[..shared]);
            candidate.filled = shared;
        }
    }

    /// Steps `traj` for its collision runs (section 2.6): the back collision (the run of
    /// colliding steps reaching the end of a candidate that ends within the lookahead),
    /// the front collision (the run from the start), then the first intermediate collision.
    fn collision_runs(&mut self, traj: &Composed2d, prefix_steps: usize) -> CollisionRuns {
        let p = self.params;
        let total = traj.total_time();
        let t_end = total.min(p.collision_lookahead);
        let last =
            ((t_end / p.collision_step + 1e-9).floor() as usize).min(self.sampled.n_steps - 1);
        self.start_candidate(last, prefix_steps);
        let mut back_start = last + 1;
        let mut back_kind = None;
        // With the destination clear the last step is free: no back collision.
        if total <= p.collision_lookahead && !self.dest_clear {
            let mut k = last;
            while let Some(kind) = self.collision_at(traj, k, prefix_steps) {
                back_start = k;
                back_kind = Some(kind);
                if k == 0 {
                    break;
                }
                k -= 1;
            }
        }
        let mut first_free = 0usize;
        let mut front_kind = None;
        while first_free < back_start {
            match self.collision_at(traj, first_free, prefix_steps) {
                Some(kind) => {
                    front_kind.get_or_insert(kind);
                    first_free += 1;
                }
                None => break,
            }
        }
        let first_collision = (first_free + 1..back_start).find_map(|k| {
            self.collision_at(traj, k, prefix_steps)
                .map(|kind| (k, kind))
        });
        CollisionRuns {
            last,
            back_start,
            first_free,
            front_kind,
            back_kind,
            first_collision,
        }
    }

    /// Rates one candidate by eq. (1) to (6), stepping every `collision_step` up to the
    /// lookahead or its end; stops at the first intermediate collision (all terms known).
    /// Steps `k < prefix_steps` lie on the current first trajectory (cached).
    pub(crate) fn rate(
        &mut self,
        traj: &Composed2d,
        prefix_steps: usize,
    ) -> (Penalty, CollisionInfo) {
        let p = self.params;
        let dt = p.collision_step;
        let t_cl = p.collision_lookahead;
        let runs = self.collision_runs(traj, prefix_steps);
        let always = runs.first_free >= runs.back_start;
        let mut info = CollisionInfo {
            always_colliding: always,
            fully_stepped: runs.first_collision.is_none(),
            front_collision_duration: if always {
                0.0
            } else {
                runs.first_free as f64 * dt
            },
            back_collision_duration: if runs.back_start <= runs.last && !always {
                (runs.last + 1 - runs.back_start) as f64 * dt
            } else {
                0.0
            },
            ..CollisionInfo::default()
        };
        if let Some((first_collision_step, kind)) = runs.first_collision {
            let t = first_collision_step as f64 * dt;
            info.first_collision_time = Some(t);
            info.first_collision_kind = Some(kind);
            info.first_collision_moving =
                obstacle_moving(self.sampled, traj.position(t), first_collision_step, kind);
        } else if always || runs.first_free > 0 {
            // Every step colliding may all be the back collision's (stepped from the end).
            info.first_collision_kind = runs.front_kind.or(runs.back_kind);
        }
        let total = traj.total_time();
        let pos_at_lookahead = if total >= t_cl {
            traj.position(t_cl)
        } else {
            traj.target()
        };
        let first_free_time = runs.first_free as f64 * dt;
        let border_excess = self.border.map_or(0.0, |(area, at_start)| {
            let e = excursion(traj, area) - at_start;
            if e > BORDER_TOLERANCE {
                e
            } else {
                0.0
            }
        });
        let pen = penalty_of(
            p,
            total,
            pos_at_lookahead,
            self.dest,
            &info,
            first_free_time,
            border_excess,
        );
        (pen, info)
    }

    /// Adds the candidate to the debug record when it is on.
    pub(crate) fn record(&mut self, r: &RatedCandidate) {
        if let Some(d) = self.debug.as_deref_mut() {
            d.push(DebugCandidate {
                kind: r.kind,
                intermediate_destination: r.intermediate.unwrap_or(self.dest),
                t_switch: r.t_switch,
                penalty: r.penalty,
                collision: r.collision,
            });
        }
    }

    /// Number of collision steps strictly before the switch time `t_s` (they lie on the
    /// first trajectory).
    #[inline]
    pub(crate) fn prefix_steps(&self, t_s: f64) -> usize {
        let dt = self.params.collision_step;
        let mut n = (t_s / dt).ceil().max(0.0) as usize;
        while n > 0 && (n - 1) as f64 * dt >= t_s {
            n -= 1;
        }
        while (n as f64) * dt < t_s {
            n += 1;
        }
        n.min(self.scratch.first_collisions.len())
    }

    /// Generates and rates the combination switching from `first` at `t_s` to the
    /// destination (section 2.4).
    pub(crate) fn rate_switch(
        &mut self,
        first: &Traj2d,
        t_s: f64,
        intermediate: DVec2,
        kind: CandidateKind,
    ) -> Result<RatedCandidate, PlanError> {
        let traj = Composed2d::new(*first, t_s, self.dest, self.limits)?;
        self.counters.trajectories_generated += 1;
        self.counters.candidates += 1;
        let prefix_steps = self.prefix_steps(traj.t_switch());
        let (penalty, collision) = self.rate(&traj, prefix_steps);
        let compared_penalty = if kind == CandidateKind::Previous {
            continuation_penalty(self.params, self.grace_start, &penalty, &collision)
        } else {
            penalty.total
        };
        let r = RatedCandidate {
            t_switch: traj.t_switch(),
            compared_penalty,
            kind,
            intermediate: Some(intermediate),
            penalty,
            collision,
        };
        self.record(&r);
        Ok(r)
    }

    /// A lower bound of the penalty of the combination switching from `first` at `t_s`,
    /// and whether it is known to collide: the switch time plus a lower bound of the second
    /// trajectory's time (eq. (1)), plus eq. (2), (4), (5) when stepping the first
    /// trajectory before the switch already found them.
    pub(crate) fn penalty_bound(
        &mut self,
        first: &Traj2d,
        t_s: f64,
        kind: CandidateKind,
    ) -> (f64, bool) {
        let p = self.params;
        let s = first.state(t_s);
        let time_bound = if self.bound_valid {
            t_s + lower_bound_2d(s.pos, s.vel, self.dest, self.limits.vmax, self.limits.amax)
        } else {
            t_s
        };
        let prefix_steps = self.prefix_steps(t_s);
        self.scan_first_trajectory(prefix_steps);
        let scan = self.scratch.scan;
        let start_colliding = matches!(self.scratch.start_collision, Some(Some(_)));
        let known = match (scan.first_free, scan.first_collision) {
            // An intermediate collision before the switch (no back collision can contain
            // it when the destination is clear); a graced one of the previous destination
            // does not count.
            (Some(first_free_step), Some(first_collision_step))
                if first_collision_step < prefix_steps
                    && self.dest_clear
                    && (kind != CandidateKind::Previous
                        || (first_collision_step as f64 * p.collision_step) < self.grace_start) =>
            {
                KnownBeforeSwitch::IntermediateCollision {
                    first_free_step,
                    first_collision_step,
                }
            }
            _ if start_colliding => KnownBeforeSwitch::StartColliding,
            _ => KnownBeforeSwitch::Nothing,
        };
        penalty_lower_bound(p, time_bound, known)
    }
}

//! The search of one planning call (sections 2.3, 2.4, 2.6): direct trajectory, intermediate
//! destinations, collision stepping, penalties, hysteresis, safety.
//!
//! Speed without changing the result:
//! * obstacle shapes are sampled once per call at the collision steps (t = 0, 0.1, ... 3 s)
//!   into buffers owned by the planner; circles are tested by squared distance;
//! * per candidate and window of steps, only obstacles whose bounding box over that window
//!   meets the candidate's bounding box over that window are tested;
//! * a candidate whose total time (or a cheap lower bound of it, [`crate::bound`]) is not
//!   below the best penalty it would have to beat is not generated or stepped; it can never
//!   be chosen. Whether it is collision-free matters only for "stop stepping along this
//!   intermediate destination", and is checked lazily when a later switch time of the same
//!   intermediate destination could still win;
//! * stepping stops at the first intermediate collision: then every penalty term is known;
//! * the collision flags of the first trajectory's steps before the switch time are shared
//!   by all switch times of one intermediate destination, and the start step by all
//!   candidates.

use crate::bound::lower_bound_2d;
use crate::obstacle::{ObstacleEntry, ObstacleKind, ObstacleSet, Shape};
use crate::{
    CandidateKind, CollisionInfo, DebugCandidate, Penalty, PlanCounters, PlanError, PlanRequest,
    PlanResult, PlannerParams, Safety, Sampling,
};
use glam::DVec2;
use rand::{Rng, SeedableRng};
use sslplan_trajectory::{Composed2d, Limits, Traj2d};

/// Steps per culling window.
const WINDOW: usize = 8;
/// Tolerance of the pruning comparison (s).
const PRUNE_EPS: f64 = 1e-9;

#[derive(Debug, Clone, Copy, Default)]
struct Circle {
    center: DVec2,
    r2: f64,
}

#[derive(Debug, Clone, Copy)]
struct Aabb {
    min: DVec2,
    max: DVec2,
}

impl Aabb {
    const EMPTY: Aabb = Aabb {
        min: DVec2::splat(f64::INFINITY),
        max: DVec2::splat(f64::NEG_INFINITY),
    };
    #[inline]
    fn add_point(&mut self, p: DVec2) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }
}

/// Obstacles sampled at the collision steps of one call (read-only while rating).
#[derive(Debug, Clone, Default)]
struct Sampled {
    n_steps: usize,
    n_windows: usize,
    n_circ: usize,
    n_other: usize,
    /// `circles[k * n_circ + j]`: circle obstacle j at step k.
    circles: Vec<Circle>,
    circle_kind: Vec<ObstacleKind>,
    /// `circle_box[w * n_circ + j]`: its bounding box over the steps of window w.
    circle_box: Vec<Aabb>,
    /// The same boxes as separate coordinate arrays (for a branch-free culling loop).
    box_min_x: Vec<f64>,
    box_min_y: Vec<f64>,
    box_max_x: Vec<f64>,
    box_max_y: Vec<f64>,
    /// `others[k * n_other + j]`: any other obstacle j at step k.
    others: Vec<Shape>,
    other_kind: Vec<ObstacleKind>,
}

/// Positions of one trajectory at the collision steps, with its culled obstacle lists.
#[derive(Debug, Clone, Default)]
struct Track {
    /// Positions at the steps; `positions[..filled]` are valid, `n` steps in all.
    positions: Vec<DVec2>,
    filled: usize,
    n: usize,
    /// Culled circle indices per window: `lists[w * n_circ ..][.. list_len[w]]`.
    lists: Vec<u16>,
    list_len: Vec<u32>,
}

impl Track {
    fn prepare(&mut self, n_windows: usize, n_circ: usize, n_steps: usize) {
        self.positions.resize(n_steps, DVec2::ZERO);
        self.positions.truncate(n_steps);
        self.lists.resize(n_windows * n_circ, 0);
        self.list_len.resize(n_windows, NOT_BUILT);
        self.list_len.truncate(n_windows);
    }

    /// Starts a new trajectory of `n` steps; positions are computed when first needed.
    #[inline]
    fn start(&mut self, n: usize) {
        self.n = n.min(self.positions.len());
        self.filled = 0;
        for l in self.list_len.iter_mut() {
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
}

/// What stepping the current first trajectory found so far (shared by its switch times).
#[derive(Debug, Clone, Copy, Default)]
struct PrefixScan {
    /// Steps `0..scanned` have flags.
    scanned: usize,
    /// The first non-colliding step, once found.
    first_free: Option<usize>,
    /// The first colliding step after `first_free`.
    collision: Option<usize>,
}

/// Per-call scratch space.
#[derive(Debug, Clone, Default)]
struct Scratch {
    /// The candidate being rated.
    cand: Track,
    /// The current first trajectory.
    first: Track,
    /// Collision flags of the current first trajectory's steps: `None` unknown.
    prefix: Vec<Option<Option<ObstacleKind>>>,
    scan: PrefixScan,
    /// The start step's flag, shared by all candidates of a call.
    step0: Option<Option<ObstacleKind>>,
    /// Switch times skipped by pruning, not yet known to be collision-free or not.
    pending: Vec<f64>,
}

const NOT_BUILT: u32 = u32::MAX;

/// What the planner carries from one call to the next, plus reusable buffers.
#[derive(Debug, Clone, Default)]
pub(crate) struct State {
    previous: Option<Previous>,
    previous_intermediate: Option<DVec2>,
    debug: Vec<DebugCandidate>,
    sampled: Sampled,
    scratch: Scratch,
    calls: u64,
    /// The previous call chose a continuation whose collision was graced (committed).
    previous_graced: bool,
}

#[derive(Debug, Clone, Copy)]
struct Previous {
    trajectory: Composed2d,
    time: Option<f64>,
}

impl State {
    pub(crate) fn reset(&mut self) {
        self.previous = None;
        self.previous_intermediate = None;
        self.previous_graced = false;
    }
    pub(crate) fn previous_intermediate(&self) -> Option<DVec2> {
        self.previous_intermediate
    }
    pub(crate) fn previous_trajectory(&self) -> Option<&Composed2d> {
        self.previous.as_ref().map(|p| &p.trajectory)
    }
    pub(crate) fn debug_candidates(&self) -> &[DebugCandidate] {
        &self.debug
    }
}

fn check(name: &'static str, value: f64) -> Result<(), PlanError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(PlanError::NonFinite { name, value })
    }
}

/// A rated candidate (its trajectory is rebuilt from these for the chosen one only, which
/// saves copying trajectories around).
#[derive(Debug, Clone, Copy)]
struct Rated {
    t_switch: f64,
    /// What candidates are compared by: the penalty, except for the previous destination's
    /// candidates whose only collision is at least the grace time ahead (then without eq.
    /// (2) and (4)).
    rank: f64,
    kind: CandidateKind,
    intermediate: Option<DVec2>,
    penalty: Penalty,
    collision: CollisionInfo,
}

impl Rated {
    #[inline]
    fn collision_free(&self) -> bool {
        self.penalty.collision == 0.0
    }
}

/// Where the grace of the previous plan's continuation starts (s from now): the last
/// `previous_collision_grace` seconds of the lookahead, or from `committed_collision_time`
/// on when the previous call already chose a continuation with a graced collision.
fn grace_start(p: &PlannerParams, committed: bool) -> f64 {
    let late = p.collision_lookahead - p.previous_collision_grace;
    if committed && p.previous_collision_grace > 0.0 {
        late.min(p.committed_collision_time)
    } else {
        late
    }
}

/// What a continuation of the previous plan is compared by: its penalty, without eq. (2)
/// and (4) when its only collision lies in the last `previous_collision_grace` seconds of
/// the lookahead, and without eq. (2) when it lies from `start` on (hysteresis grace,
/// ours).
fn continuation_rank(
    p: &PlannerParams,
    start: f64,
    penalty: &Penalty,
    collision: &CollisionInfo,
) -> f64 {
    let late = p.collision_lookahead - p.previous_collision_grace;
    match collision.first_collision_time {
        Some(t_fc)
            if t_fc
                >= if collision.first_collision_moving && !p.committed_moving_obstacles {
                    late
                } else {
                    start.min(late)
                }
                && collision.front_collision_duration == 0.0
                && !collision.always_colliding =>
        {
            if t_fc >= late {
                penalty.total - penalty.collision - penalty.first_collision
            } else {
                penalty.total - penalty.collision
            }
        }
        _ => penalty.total,
    }
}

/// Everything of one call while rating.
struct Ctx<'a> {
    params: &'a PlannerParams,
    sampled: &'a Sampled,
    scratch: &'a mut Scratch,
    debug: Option<&'a mut Vec<DebugCandidate>>,
    dest: DVec2,
    limits: Limits,
    start_pos: DVec2,
    start_vel: DVec2,
    /// The current first trajectory (of the intermediate destination being stepped).
    first: Traj2d,
    /// Pruning allowed (off while the debug record is on).
    prune: bool,
    /// The lower bound is valid (start speed within the limit).
    bound_valid: bool,
    /// No obstacle comes near the destination at any step, so no candidate has a back
    /// collision.
    dest_clear: bool,
    /// Where the continuation's grace starts ([`grace_start`]).
    grace_start: f64,
    counters: PlanCounters,
}

/// The penalty of eq. (1) to (6) from the stepping results.
fn penalty_from(
    p: &PlannerParams,
    total_time: f64,
    pos_at_lookahead: DVec2,
    dest: DVec2,
    info: &CollisionInfo,
    first_free_time: f64,
) -> Penalty {
    let t_cl = p.collision_lookahead;
    let front_present = info.front_collision_duration > 0.0;
    let collision_present =
        info.always_colliding || front_present || info.first_collision_time.is_some();
    let mut pen = Penalty {
        total_time, // eq. (1)
        ..Penalty::default()
    };
    if collision_present {
        pen.collision = p.collision_penalty; // eq. (2)
    }
    if total_time >= t_cl {
        pen.far_collision = (pos_at_lookahead - dest).length().max(0.0); // eq. (3)
    }
    if let Some(t_fc) = info.first_collision_time {
        // eq. (4), the first collision time counted from the first non-colliding step
        pen.first_collision = (t_cl - (t_fc - first_free_time)).max(0.0);
    }
    if !info.always_colliding {
        pen.front_collision = p.front_collision_factor * info.front_collision_duration;
        // eq. (5)
    }
    pen.total = pen.total_time
        + pen.collision
        + pen.far_collision
        + pen.first_collision
        + pen.front_collision; // eq. (6)
    pen
}

impl Ctx<'_> {
    /// Collision flag of step `k` of the candidate `traj`; steps before `prefix_steps` lie
    /// on the current first trajectory and use its cached flags.
    #[inline]
    fn flag(&mut self, traj: &Composed2d, k: usize, prefix_steps: usize) -> Option<ObstacleKind> {
        if k < prefix_steps || k == 0 {
            return self.prefix_flag(k);
        }
        hit(
            self.params,
            self.sampled,
            &mut self.scratch.cand,
            &|t| traj.position(t),
            &mut self.counters,
            k,
        )
    }

    /// Collision flag of step `k` of the current first trajectory (cached); step 0 is the
    /// start, the same for every candidate.
    #[inline]
    fn prefix_flag(&mut self, k: usize) -> Option<ObstacleKind> {
        if k == 0 {
            if let Some(f) = self.scratch.step0 {
                return f;
            }
            let start = self.start_pos;
            let n = self.scratch.first.n;
            self.scratch.first.start(self.sampled.n_steps);
            let f = hit(
                self.params,
                self.sampled,
                &mut self.scratch.first,
                &|_| start,
                &mut self.counters,
                0,
            );
            // The track held the start only for this; let it refill.
            self.scratch.first.start(n);
            self.scratch.step0 = Some(f);
            return f;
        }
        if let Some(f) = self.scratch.prefix[k] {
            return f;
        }
        let first = self.first;
        let f = hit(
            self.params,
            self.sampled,
            &mut self.scratch.first,
            &|t| first.position(t),
            &mut self.counters,
            k,
        );
        self.scratch.prefix[k] = Some(f);
        f
    }

    /// Extends the scan of the first trajectory to the steps `0..steps` (until its first
    /// intermediate collision).
    fn scan_prefix(&mut self, steps: usize) {
        let steps = steps.min(self.scratch.first.n);
        while self.scratch.scan.scanned < steps && self.scratch.scan.collision.is_none() {
            let k = self.scratch.scan.scanned;
            let f = self.prefix_flag(k);
            let scan = &mut self.scratch.scan;
            match (f, scan.first_free) {
                (None, None) => scan.first_free = Some(k),
                (Some(_), Some(_)) => scan.collision = Some(k),
                _ => {}
            }
            scan.scanned = k + 1;
        }
    }

    /// Rates one candidate by eq. (1) to (6), stepping every `collision_step` up to the
    /// lookahead or its end; stops at the first intermediate collision (all terms known).
    /// Steps `k < prefix_steps` lie on the current first trajectory (cached flags).
    fn rate(&mut self, traj: &Composed2d, prefix_steps: usize) -> (Penalty, CollisionInfo) {
        let p = self.params;
        let dt = p.collision_step;
        let t_cl = p.collision_lookahead;
        let total = traj.total_time();
        let t_end = total.min(t_cl);
        let last = ((t_end / dt + 1e-9).floor() as usize).min(self.sampled.n_steps - 1);
        self.scratch.cand.start(last + 1);
        // The steps before the switch lie on the first trajectory: reuse its positions.
        let shared = prefix_steps
            .min(self.scratch.first.filled)
            .min(self.scratch.cand.n);
        if shared > 0 {
            let (cand, first) = (&mut self.scratch.cand, &self.scratch.first);
            cand.positions[..shared].copy_from_slice(&first.positions[..shared]);
            cand.filled = shared;
        }
        let mut info = CollisionInfo::default();

        // Back collision: the run of colliding steps reaching the end (ends in the lookahead).
        let mut back_start = last + 1;
        // With the destination clear the last step is free: no back collision.
        if total <= t_cl && !self.dest_clear {
            let mut k = last;
            loop {
                if self.flag(traj, k, prefix_steps).is_none() {
                    break;
                }
                back_start = k;
                if k == 0 {
                    break;
                }
                k -= 1;
            }
        }
        // Front collision: the run of colliding steps from the start.
        let mut first_free = 0usize;
        let mut front_kind = None;
        while first_free < back_start {
            match self.flag(traj, first_free, prefix_steps) {
                Some(kind) => {
                    front_kind.get_or_insert(kind);
                    first_free += 1;
                }
                None => break,
            }
        }
        let always = first_free >= back_start;
        // The first intermediate collision.
        let mut first_collision = None;
        let mut k = first_free + 1;
        while k < back_start {
            if let Some(kind) = self.flag(traj, k, prefix_steps) {
                first_collision = Some((k, kind));
                break;
            }
            k += 1;
        }
        info.always_colliding = always;
        info.fully_stepped = first_collision.is_none();
        info.front_collision_duration = if always { 0.0 } else { first_free as f64 * dt };
        info.back_collision_duration = if back_start <= last && !always {
            (last + 1 - back_start) as f64 * dt
        } else {
            0.0
        };
        if let Some((kc, kind)) = first_collision {
            info.first_collision_time = Some(kc as f64 * dt);
            info.first_collision_kind = Some(kind);
            info.first_collision_moving =
                obstacle_moving(self.sampled, traj.position(kc as f64 * dt), kc, kind);
        } else if always || first_free > 0 {
            info.first_collision_kind = front_kind;
        }
        let pos_at_lookahead = if total >= t_cl {
            traj.position(t_cl)
        } else {
            traj.target()
        };
        let pen = penalty_from(
            p,
            total,
            pos_at_lookahead,
            self.dest,
            &info,
            first_free as f64 * dt,
        );
        (pen, info)
    }

    fn record(&mut self, r: &Rated) {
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
    fn prefix_steps(&self, t_s: f64) -> usize {
        let dt = self.params.collision_step;
        let mut n = (t_s / dt).ceil().max(0.0) as usize;
        while n > 0 && (n - 1) as f64 * dt >= t_s {
            n -= 1;
        }
        while (n as f64) * dt < t_s {
            n += 1;
        }
        n.min(self.scratch.prefix.len())
    }

    /// Generates and rates the combination switching from `first` at `t_s`.
    fn rate_switch(
        &mut self,
        first: &Traj2d,
        t_s: f64,
        p: DVec2,
        kind: CandidateKind,
    ) -> Result<Rated, PlanError> {
        let traj = Composed2d::new(*first, t_s, self.dest, self.limits)?;
        self.counters.trajectories_generated += 1;
        self.counters.candidates += 1;
        let prefix_steps = self.prefix_steps(traj.t_switch());
        let (penalty, collision) = self.rate(&traj, prefix_steps);
        let rank = if kind == CandidateKind::Previous {
            continuation_rank(self.params, self.grace_start, &penalty, &collision)
        } else {
            penalty.total
        };
        let r = Rated {
            t_switch: traj.t_switch(),
            rank,
            kind,
            intermediate: Some(p),
            penalty,
            collision,
        };
        self.record(&r);
        Ok(r)
    }

    /// A lower bound on the penalty of the combination switching at `t_s`, and whether it
    /// is known to collide, from the switch state and the first trajectory's stepping.
    fn penalty_bound(&mut self, first: &Traj2d, t_s: f64, kind: CandidateKind) -> (f64, bool) {
        let p = self.params;
        let s = first.state(t_s);
        let mut lb = if self.bound_valid {
            t_s + lower_bound_2d(s.pos, s.vel, self.dest, self.limits.vmax, self.limits.amax)
        } else {
            t_s
        };
        let ps = self.prefix_steps(t_s);
        self.scan_prefix(ps);
        let scan = self.scratch.scan;
        let dt = p.collision_step;
        let start_colliding = matches!(self.scratch.step0, Some(Some(_)));
        match (scan.first_free, scan.collision) {
            // An intermediate collision before the switch: eq. (2), (4), (5) are known
            // (no back collision can contain it when the destination is clear).
            (Some(kf), Some(kc))
                if kc < ps
                    && self.dest_clear
                    && (kind != CandidateKind::Previous || (kc as f64 * dt) < self.grace_start) =>
            {
                lb += p.collision_penalty
                    + (p.collision_lookahead - (kc - kf) as f64 * dt).max(0.0)
                    + p.front_collision_factor * kf as f64 * dt;
                (lb, true)
            }
            // Starting inside an obstacle: a collision is present, eq. (2).
            _ if start_colliding => (lb + p.collision_penalty, true),
            _ => (lb, false),
        }
    }

    /// Section 2.4: steps the switch time along the trajectory to `p` every `switch_step`
    /// and rates each combination, stopping at the first collision-free one when
    /// `stop_at_free` (new destinations; the previous one is rated on its whole finer grid so
    /// that the continuation of the previous plan is always among its candidates).
    /// Candidates that cannot get below `threshold(best)` are pruned. Updates `best` when one
    /// is better.
    #[allow(clippy::too_many_arguments)]
    fn along_intermediate(
        &mut self,
        p: DVec2,
        switch_step: f64,
        anchor: Option<f64>,
        stop_at_free: bool,
        kind: CandidateKind,
        best: &mut Option<Rated>,
        threshold: &dyn Fn(&Option<Rated>) -> f64,
    ) -> Result<(), PlanError> {
        let first = Traj2d::new(self.start_pos, self.start_vel, p, self.limits)?;
        self.counters.trajectories_generated += 1;
        let t1 = first.total_time();
        let n_steps = self.sampled.n_steps;
        self.first = first;
        self.scratch.first.start(n_steps);
        for f in self.scratch.prefix.iter_mut() {
            *f = None;
        }
        self.scratch.scan = PrefixScan::default();
        self.scratch.pending.clear();
        // Switch times j * step, or on the grid through the anchor when there is one.
        let offset = match anchor {
            Some(a) if a.is_finite() && a > 0.0 => {
                let o = a - (a / switch_step).floor() * switch_step;
                if o < 1e-6 {
                    switch_step
                } else {
                    o
                }
            }
            _ => switch_step,
        };
        let mut j = 0usize;
        loop {
            let t_s = offset + j as f64 * switch_step;
            j += 1;
            if t_s > t1 + 1e-9 || j > crate::MAX_SWITCH_TIMES {
                break;
            }
            let th = threshold(best);
            if self.prune {
                // Every later switch time has a penalty of at least its switch time, so none
                // of them can be chosen, nor can a pending one (only rated before a later
                // candidate that is rated): the rest of this destination is pruned.
                if t_s - PRUNE_EPS >= th {
                    break;
                }
                let (lb, known_colliding) = self.penalty_bound(&first, t_s, kind);
                if lb - PRUNE_EPS >= th {
                    self.counters.candidates_pruned += 1;
                    if stop_at_free && !known_colliding {
                        self.scratch.pending.push(t_s);
                    }
                    continue;
                }
            }
            // A skipped earlier switch time that is collision-free ends this destination.
            let mut i = 0;
            while i < self.scratch.pending.len() {
                let t_p = self.scratch.pending[i];
                i += 1;
                let r = self.rate_switch(&first, t_p, p, kind)?;
                if r.collision_free() {
                    self.scratch.pending.clear();
                    return Ok(());
                }
            }
            self.scratch.pending.clear();
            let r = self.rate_switch(&first, t_s, p, kind)?;
            if best.is_none_or(|b| r.rank < b.rank) {
                *best = Some(r);
            }
            if stop_at_free && r.collision_free() {
                break;
            }
        }
        Ok(())
    }
}

/// Whether `track` collides at step `k`, the kind of the obstacle hit. With the swept check
/// (default) step `k > 0` tests the motion since step `k - 1` relative to each circle
/// (exact for motion linear within a step), else only the point.
#[inline]
/// Whether the obstacle of `kind` that `p` hits at step `k` (the nearest one, as the swept
/// check also counts near misses) has moved since step 0 by more than 1 cm.
fn obstacle_moving(s: &Sampled, p: DVec2, k: usize, kind: ObstacleKind) -> bool {
    const AT_REST: f64 = 0.01;
    let mut best = f64::INFINITY;
    let mut moving = false;
    let no = s.n_other;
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
    let nc = s.n_circ;
    for j in 0..nc {
        if s.circle_kind[j] != kind {
            continue;
        }
        let c = s.circles[k * nc + j];
        let d = (p - c.center).length() - c.r2.sqrt();
        if d < best {
            best = d;
            moving = (c.center - s.circles[j].center).length() > AT_REST;
        }
    }
    moving
}

fn hit(
    params: &PlannerParams,
    s: &Sampled,
    track: &mut Track,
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
    let no = s.n_other;
    for (j, shape) in s.others[k * no..(k + 1) * no].iter().enumerate() {
        if shape.contains(p) || (swept && shape.contains(0.5 * (p + prev))) {
            counters.collision_checks += j as u32 + 1;
            return Some(s.other_kind[j]);
        }
    }
    counters.collision_checks += no as u32;
    let nc = s.n_circ;
    if nc == 0 {
        return None;
    }
    if track.list_len[w] == NOT_BUILT {
        build_list(s, track, w);
    }
    let list = &track.lists[w * nc..w * nc + track.list_len[w] as usize];
    let row = &s.circles[k * nc..(k + 1) * nc];
    if swept {
        let row_prev = &s.circles[(k - 1) * nc..k * nc];
        for (i, &j) in list.iter().enumerate() {
            let c = row[j as usize];
            // Relative motion from a to b against a circle at the origin.
            let b = p - c.center;
            let a = prev - row_prev[j as usize].center;
            let d = b - a;
            let dd = d.length_squared();
            // Cheap rejection: the segment lies within |d|/2 of its midpoint, and
            // (r + h)^2 <= 2 (r^2 + h^2).
            let mid = a + 0.5 * d;
            if mid.length_squared() >= 2.0 * (c.r2 + 0.25 * dd) {
                continue;
            }
            let u = if dd > 0.0 {
                (-a.dot(d) / dd).clamp(0.0, 1.0)
            } else {
                0.0
            };
            if (a + d * u).length_squared() < c.r2 {
                counters.collision_checks += i as u32 + 1;
                return Some(s.circle_kind[j as usize]);
            }
        }
    } else {
        for (i, &j) in list.iter().enumerate() {
            let c = row[j as usize];
            if (p - c.center).length_squared() < c.r2 {
                counters.collision_checks += i as u32 + 1;
                return Some(s.circle_kind[j as usize]);
            }
        }
    }
    counters.collision_checks += list.len() as u32;
    None
}

/// The circles whose box over window `w` (and the step before it) meets the track's
/// positions there.
fn build_list(s: &Sampled, track: &mut Track, w: usize) {
    let nc = s.n_circ;
    let k0 = (w * WINDOW).saturating_sub(1);
    let k1 = ((w + 1) * WINDOW).min(track.filled);
    let mut bb = Aabb::EMPTY;
    for p in &track.positions[k0..k1.max(k0)] {
        bb.add_point(*p);
    }
    let base = w * nc;
    let (ax, ay) = (&s.box_min_x[base..base + nc], &s.box_min_y[base..base + nc]);
    let (bx, by) = (&s.box_max_x[base..base + nc], &s.box_max_y[base..base + nc]);
    let out = &mut track.lists[base..base + nc];
    let mut n = 0usize;
    for j in 0..nc {
        if ax[j] <= bb.max.x && bb.min.x <= bx[j] && ay[j] <= bb.max.y && bb.min.y <= by[j] {
            out[n] = j as u16;
            n += 1;
        }
    }
    track.list_len[w] = n as u32;
}

/// Whether every step's obstacles stay clear of the destination by more than a trajectory
/// can be away from it in its last two collision steps (it ends at rest with acceleration at
/// most `amax`, so within `amax (2 dt)^2 / 2`), plus the obstacle's own motion in a step.
/// Then no candidate's last step collides, hence none has a back collision.
fn destination_clear(params: &PlannerParams, s: &Sampled, dest: DVec2, limits: Limits) -> bool {
    let dt = params.collision_step;
    let reach = 0.5 * limits.amax * (2.0 * dt) * (2.0 * dt) + 1e-6;
    for k in 0..s.n_steps {
        for shape in &s.others[k * s.n_other..(k + 1) * s.n_other] {
            if shape.signed_distance(dest) <= reach {
                return false;
            }
        }
        for j in 0..s.n_circ {
            let c = s.circles[k * s.n_circ + j];
            let moved = if k > 0 {
                (c.center - s.circles[(k - 1) * s.n_circ + j].center).length()
            } else {
                0.0
            };
            let r = c.r2.sqrt() + reach + moved;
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
fn project_destination(dest: DVec2, obstacles: &ObstacleSet, clearance: f64) -> DVec2 {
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

/// Samples the obstacles that count for this robot (priority map) at every step.
fn sample_obstacles(
    params: &PlannerParams,
    s: &mut Sampled,
    scratch: &mut Scratch,
    req: &PlanRequest,
    obstacles: &ObstacleSet,
) {
    let n_steps = (params.collision_lookahead / params.collision_step + 1e-9).floor() as usize + 1;
    let n_windows = n_steps.div_ceil(WINDOW);
    s.n_steps = n_steps;
    s.n_windows = n_windows;
    s.circles.clear();
    s.circle_kind.clear();
    s.circle_box.clear();
    s.others.clear();
    s.other_kind.clear();
    let counts = |e: &ObstacleEntry| {
        if let Some(tag) = e.as_obstacle().robot_tag() {
            if tag.id == req.id || tag.priority.is_some_and(|p| p < req.priority) {
                return false;
            }
        }
        true
    };
    let is_circle = |e: &ObstacleEntry| {
        matches!(
            e,
            ObstacleEntry::Circle(_)
                | ObstacleEntry::BallRestriction(_)
                | ObstacleEntry::OwnRobot(_)
                | ObstacleEntry::Opponent(_)
                | ObstacleEntry::Ball(_)
        )
    };
    for e in obstacles.entries().iter().filter(|e| counts(e)) {
        if is_circle(e) {
            s.circle_kind.push(e.as_obstacle().kind());
        } else {
            s.other_kind.push(e.as_obstacle().kind());
        }
    }
    s.n_circ = s.circle_kind.len().min(u16::MAX as usize);
    s.circle_kind.truncate(s.n_circ);
    s.n_other = s.other_kind.len();
    s.circles.resize(n_steps * s.n_circ, Circle::default());
    s.circle_box.resize(n_windows * s.n_circ, Aabb::EMPTY);
    s.others.resize(n_steps * s.n_other, Shape::Empty);
    let (mut jc, mut jo) = (0usize, 0usize);
    for e in obstacles.entries().iter().filter(|e| counts(e)) {
        if is_circle(e) {
            if jc >= s.n_circ {
                continue;
            }
            for k in 0..n_steps {
                let t = k as f64 * params.collision_step;
                let (center, radius) = match e.shape_at(t) {
                    Shape::Circle { center, radius } => (center, radius),
                    _ => (DVec2::ZERO, 0.0),
                };
                s.circles[k * s.n_circ + jc] = Circle {
                    center,
                    r2: radius * radius,
                };
                let b = &mut s.circle_box[(k / WINDOW) * s.n_circ + jc];
                b.add_point(center - DVec2::splat(radius));
                b.add_point(center + DVec2::splat(radius));
                // The swept check of a window's first step reaches back one step.
                if (k + 1) % WINDOW == 0 && (k + 1) / WINDOW < n_windows {
                    let b = &mut s.circle_box[((k + 1) / WINDOW) * s.n_circ + jc];
                    b.add_point(center - DVec2::splat(radius));
                    b.add_point(center + DVec2::splat(radius));
                }
            }
            jc += 1;
        } else {
            for k in 0..n_steps {
                let t = k as f64 * params.collision_step;
                s.others[k * s.n_other + jo] = e.shape_at(t);
            }
            jo += 1;
        }
    }
    s.box_min_x.clear();
    s.box_min_y.clear();
    s.box_max_x.clear();
    s.box_max_y.clear();
    for b in &s.circle_box {
        s.box_min_x.push(b.min.x);
        s.box_min_y.push(b.min.y);
        s.box_max_x.push(b.max.x);
        s.box_max_y.push(b.max.y);
    }
    scratch.cand.prepare(n_windows, s.n_circ, n_steps);
    scratch.first.prepare(n_windows, s.n_circ, n_steps);
    scratch.prefix.resize(n_steps, None);
    scratch.prefix.truncate(n_steps);
    scratch.step0 = None;
    scratch.pending.clear();
    if scratch.pending.capacity() < 256 {
        scratch.pending.reserve(256);
    }
}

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

pub(crate) fn plan(
    params: &PlannerParams,
    state: &mut State,
    req: &PlanRequest,
    obstacles: &ObstacleSet,
) -> Result<PlanResult, PlanError> {
    check("pos.x", req.pos.x)?;
    check("pos.y", req.pos.y)?;
    check("vel.x", req.vel.x)?;
    check("vel.y", req.vel.y)?;
    check("dest.x", req.dest.x)?;
    check("dest.y", req.dest.y)?;
    if let Some(t) = req.time {
        check("time", t)?;
    }
    req.limits.validate()?;
    state.calls += 1;
    state.debug.clear();

    // Assumed state (section 2.6): on the previous trajectory unless it differs too much.
    let mut start_pos = req.pos;
    let mut start_vel = req.vel;
    let mut state_reset = true;
    if let (Some(prev), Some(now)) = (state.previous, req.time) {
        if let Some(then) = prev.time {
            let dt = now - then;
            if dt >= 0.0 && dt.is_finite() {
                let s = prev.trajectory.state(dt);
                if s.pos.is_finite()
                    && s.vel.is_finite()
                    && (s.pos - req.pos).length() <= params.reset_position_threshold
                    && (s.vel - req.vel).length() <= params.reset_velocity_threshold
                {
                    start_pos = s.pos;
                    start_vel = s.vel;
                    state_reset = false;
                }
            }
        }
    }

    let dest = project_destination(req.dest, obstacles, params.destination_clearance);
    sample_obstacles(
        params,
        &mut state.sampled,
        &mut state.scratch,
        req,
        obstacles,
    );

    let prune = !req.debug;
    // Section 2.3: the direct trajectory first.
    let direct_traj = Traj2d::new(start_pos, start_vel, dest, req.limits)?;
    let mut ctx = Ctx {
        params,
        sampled: &state.sampled,
        scratch: &mut state.scratch,
        debug: if req.debug {
            Some(&mut state.debug)
        } else {
            None
        },
        dest,
        limits: req.limits,
        start_pos,
        start_vel,
        first: direct_traj,
        prune,
        bound_valid: start_vel.length() <= req.limits.vmax,
        dest_clear: destination_clear(params, &state.sampled, dest, req.limits),
        grace_start: grace_start(params, state.previous_graced && !state_reset),
        counters: PlanCounters::default(),
    };

    // Traj2d::new scales a start speed slightly above vmax down; use what it used.
    let start_vel = direct_traj.velocity(0.0);
    ctx.start_vel = start_vel;
    ctx.bound_valid = start_vel.length() <= req.limits.vmax + 1e-6;
    ctx.counters.trajectories_generated += 1;
    ctx.counters.candidates += 1;
    let direct = Composed2d::single(direct_traj);
    let (penalty, collision) = ctx.rate(&direct, 0);
    // The previous plan as seen from now, when it continues from the assumed state: its
    // switch time, or `None` once that has passed (then the direct trajectory continues
    // it) or when there is no plan to continue.
    let anchor = match (state.previous, req.time) {
        (Some(prev), Some(now)) if !state_reset => prev
            .time
            .map(|then| prev.trajectory.t_switch() - (now - then)),
        _ => None,
    };
    // Ours: the direct trajectory continues the previous plan when that was direct or its
    // switch time has passed; it then gets the same grace as the previous intermediate
    // destination's candidates.
    let direct_continues = params.direct_continuation_grace
        && !state_reset
        && match (state.previous, anchor) {
            (Some(prev), Some(a)) => prev.trajectory.second().is_none() || a <= 1e-9,
            _ => false,
        };
    let direct = Rated {
        t_switch: direct.t_switch(),
        rank: if direct_continues {
            continuation_rank(params, ctx.grace_start, &penalty, &collision)
        } else {
            penalty.total
        },
        kind: CandidateKind::Direct,
        intermediate: None,
        penalty,
        collision,
    };
    ctx.record(&direct);

    let chosen = if direct.collision_free() {
        direct
    } else {
        let bonus = params.hysteresis_bonus;
        // Hysteresis first: the previous intermediate destination with the finer step. It is
        // only chosen when not worse than the new best plus the bonus, and the new best is
        // at most the direct penalty, so combinations above that need no stepping.
        let mut previous: Option<Rated> = None;
        // The finer switch grid runs through the previous switch time as seen from now, so
        // the previous plan itself is one of the candidates.
        let anchor = match (state.previous, req.time) {
            (Some(prev), Some(now)) => prev
                .time
                .map(|then| prev.trajectory.t_switch() - (now - then)),
            _ => None,
        };
        if let Some(p) = state.previous_intermediate {
            let limit = direct.rank + bonus;
            ctx.along_intermediate(
                p,
                params.hysteresis_step,
                anchor,
                false,
                CandidateKind::Previous,
                &mut previous,
                &|b: &Option<Rated>| match b {
                    Some(b) => b.rank.min(limit + PRUNE_EPS * 2.0),
                    None => limit + PRUNE_EPS * 2.0,
                },
            )?;
        }
        // Section 2.4: new intermediate destinations. A new candidate is only chosen when
        // below both the best new one so far and the previous one minus the bonus.
        let prev_limit = previous.map_or(f64::INFINITY, |r| r.rank - bonus);
        let mut best_new = Some(direct);
        let dir = {
            let d = dest - start_pos;
            let l = d.length();
            if l > 1e-9 {
                d / l
            } else {
                DVec2::X
            }
        };
        let mut rng =
            rand_chacha::ChaCha8Rng::seed_from_u64(params.random_seed.wrapping_add(state.calls));
        let n = params.num_intermediate_destinations();
        let threshold = |b: &Option<Rated>| b.map_or(f64::INFINITY, |b| b.rank).min(prev_limit);
        for i in 0..n {
            let p = match params.sampling {
                Sampling::Systematic => systematic_destination(params, i, start_pos, dir),
                Sampling::Random => {
                    let r_max = params.distance_offset
                        + (params.num_distances.max(1) - 1) as f64 * params.distance_step;
                    let angle: f64 = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
                    let dist: f64 = rng.random_range(params.distance_offset..=r_max);
                    start_pos + DVec2::from_angle(angle) * dist
                }
            };
            ctx.along_intermediate(
                p,
                params.switch_step,
                None,
                true,
                CandidateKind::Sampled,
                &mut best_new,
                &threshold,
            )?;
        }
        let best_new = best_new.unwrap_or(direct);
        match previous {
            Some(prev) if best_new.rank + bonus >= prev.rank => prev,
            _ => best_new,
        }
    };

    let counters = ctx.counters;
    // The chosen trajectory, generated again from the same inputs (deterministic).
    let trajectory = match chosen.intermediate {
        None => Composed2d::single(direct_traj),
        Some(p) => {
            let first = Traj2d::new(start_pos, start_vel, p, req.limits)?;
            Composed2d::new(first, chosen.t_switch, dest, req.limits)?
        }
    };
    let safety = safety_verdict(params, &chosen, start_vel, req.limits);
    state.previous_intermediate = chosen.intermediate;
    state.previous_graced = chosen.rank < chosen.penalty.total;
    state.previous = Some(Previous {
        trajectory,
        time: req.time,
    });
    Ok(PlanResult {
        trajectory,
        kind: chosen.kind,
        intermediate_destination: chosen.intermediate,
        t_switch: trajectory.t_switch(),
        dest,
        start_pos,
        start_vel,
        state_reset,
        penalty: chosen.penalty,
        collision: chosen.collision,
        safety,
        counters,
    })
}

/// Section 2.6: slow down or brake for a collision soon on the chosen trajectory.
fn safety_verdict(p: &PlannerParams, r: &Rated, start_vel: DVec2, limits: Limits) -> Safety {
    let (Some(t), Some(kind)) = (
        r.collision.first_collision_time,
        r.collision.first_collision_kind,
    ) else {
        return Safety::Free;
    };
    let speed = start_vel.length();
    if t <= p.emergency_brake_time && speed > p.emergency_brake_speed {
        return Safety::EmergencyBrake {
            time_to_collision: t,
            kind,
        };
    }
    let horizon = match kind {
        ObstacleKind::OwnRobot | ObstacleKind::Opponent | ObstacleKind::Ball => p.slow_down_time,
        _ => p.slow_down_time_static,
    };
    if t <= horizon {
        Safety::ReduceSpeed {
            vmax: (p.slow_down_factor * limits.vmax).max(1e-3),
            time_to_collision: t,
            kind,
        }
    } else {
        Safety::Free
    }
}

//! The search of one planning call (sections 2.3, 2.4, 2.6): direct trajectory, intermediate
//! destinations, collision stepping, penalties, hysteresis, safety.

use crate::obstacle::{ObstacleEntry, ObstacleKind, ObstacleSet, Shape};
use crate::{
    CandidateKind, CollisionInfo, DebugCandidate, Penalty, PlanCounters, PlanError, PlanRequest,
    PlanResult, PlannerParams, Safety, Sampling,
};
use glam::DVec2;
use rand::{Rng, SeedableRng};
use sslplan_trajectory::{Composed2d, Limits, Traj2d};

/// What the planner carries from one call to the next, plus reusable buffers.
#[derive(Debug, Clone, Default)]
pub(crate) struct State {
    previous: Option<Previous>,
    previous_intermediate: Option<DVec2>,
    debug: Vec<DebugCandidate>,
    /// Obstacle shapes per collision step: `shapes[k * n + j]` for step k, obstacle j.
    shapes: Vec<Shape>,
    kinds: Vec<ObstacleKind>,
    calls: u64,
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

/// Everything fixed during one call.
struct Ctx<'a> {
    params: &'a PlannerParams,
    shapes: &'a [Shape],
    kinds: &'a [ObstacleKind],
    n_obstacles: usize,
    n_steps: usize,
    dest: DVec2,
    limits: Limits,
    counters: PlanCounters,
}

/// A rated candidate.
#[derive(Debug, Clone, Copy)]
struct Rated {
    trajectory: Composed2d,
    kind: CandidateKind,
    intermediate: Option<DVec2>,
    penalty: Penalty,
    collision: CollisionInfo,
}

impl Rated {
    fn collision_free(&self) -> bool {
        self.penalty.collision == 0.0
    }
}

impl Ctx<'_> {
    /// Whether `p` collides at step `k`; the kind of the first obstacle hit.
    #[inline]
    fn colliding_at(&mut self, k: usize, p: DVec2) -> Option<ObstacleKind> {
        let row = &self.shapes[k * self.n_obstacles..(k + 1) * self.n_obstacles];
        for (j, s) in row.iter().enumerate() {
            if s.contains(p) {
                self.counters.collision_checks += j as u32 + 1;
                return Some(self.kinds[j]);
            }
        }
        self.counters.collision_checks += self.n_obstacles as u32;
        None
    }

    /// Rates one candidate by eq. (1) to (6), stepping every `collision_step` up to the
    /// lookahead (or the end). Stops once every term is known unless `full`.
    fn rate(&mut self, traj: &Composed2d, full: bool) -> (Penalty, CollisionInfo) {
        let p = self.params;
        let dt = p.collision_step;
        let t_cl = p.collision_lookahead;
        let total = traj.total_time();
        let t_end = total.min(t_cl);
        let last = ((t_end / dt + 1e-9).floor() as usize).min(self.n_steps - 1);
        let ends_inside_lookahead = total <= t_cl;
        let mut info = CollisionInfo::default();

        // Back collision: the run of colliding steps that reaches the end (only when the
        // trajectory ends within the lookahead).
        let mut back_start = last + 1;
        if ends_inside_lookahead {
            let mut k = last as isize;
            while k >= 0 {
                self.counters.steps += 1;
                let pos = traj.position(k as f64 * dt);
                if self.colliding_at(k as usize, pos).is_none() {
                    break;
                }
                back_start = k as usize;
                k -= 1;
            }
        }
        // Front collision.
        let mut first_free = 0usize;
        let mut front_kind = None;
        while first_free < back_start {
            self.counters.steps += 1;
            let pos = traj.position(first_free as f64 * dt);
            match self.colliding_at(first_free, pos) {
                Some(kind) => {
                    front_kind.get_or_insert(kind);
                    first_free += 1;
                }
                None => break,
            }
        }
        let always = back_start == 0 || first_free >= back_start.min(last + 1);
        // Intermediate collision.
        let mut first_collision = None;
        let mut k = first_free + 1;
        while k < back_start {
            self.counters.steps += 1;
            let pos = traj.position(k as f64 * dt);
            if let Some(kind) = self.colliding_at(k, pos) {
                first_collision = Some((k, kind));
                break;
            }
            k += 1;
        }
        let _ = full;
        info.always_colliding = always;
        info.fully_stepped = true;
        info.front_collision_duration = if always { 0.0 } else { first_free as f64 * dt };
        info.back_collision_duration = if back_start <= last {
            (last + 1 - back_start) as f64 * dt
        } else {
            0.0
        };
        if let Some((kc, kind)) = first_collision {
            info.first_collision_time = Some(kc as f64 * dt);
            info.first_collision_kind = Some(kind);
        } else if let Some(kind) = front_kind {
            info.first_collision_kind = Some(kind);
        }
        let collision_present = always || first_free > 0 || first_collision.is_some();
        let mut pen = Penalty {
            total_time: total, // eq. (1)
            ..Penalty::default()
        };
        if collision_present {
            pen.collision = p.collision_penalty; // eq. (2)
        }
        if total >= t_cl {
            pen.far_collision = (traj.position(t_cl) - self.dest).length().max(0.0);
            // eq. (3)
        }
        if let Some((kc, _)) = first_collision {
            let t_fc = (kc - first_free) as f64 * dt;
            pen.first_collision = (t_cl - t_fc).max(0.0); // eq. (4)
        }
        if !always {
            pen.front_collision = p.front_collision_factor * info.front_collision_duration;
            // eq. (5)
        }
        pen.total = pen.total_time
            + pen.collision
            + pen.far_collision
            + pen.first_collision
            + pen.front_collision; // eq. (6)
        (pen, info)
    }
}

/// Projects the destination out of defense areas and into the field border obstacle.
fn project_destination(dest: DVec2, obstacles: &ObstacleSet, clearance: f64) -> DVec2 {
    let mut d = dest;
    for _ in 0..3 {
        let mut moved = false;
        for e in obstacles.entries() {
            if matches!(
                e,
                ObstacleEntry::DefenseArea(_) | ObstacleEntry::FieldBorder(_)
            ) {
                let s = e.shape_at(0.0);
                if s.contains(d) {
                    d = s.project_out(d, clearance);
                    moved = true;
                }
            }
        }
        if !moved {
            break;
        }
    }
    if d.is_finite() {
        d
    } else {
        dest
    }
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
                if (s.pos - req.pos).length() <= params.reset_position_threshold
                    && (s.vel - req.vel).length() <= params.reset_velocity_threshold
                    && s.pos.is_finite()
                    && s.vel.is_finite()
                {
                    start_pos = s.pos;
                    start_vel = s.vel;
                    state_reset = false;
                }
            }
        }
    }

    let dest = project_destination(req.dest, obstacles, params.destination_clearance);

    // Obstacle shapes per step, with the priority map applied.
    let n_steps = (params.collision_lookahead / params.collision_step + 1e-9).floor() as usize + 1;
    state.shapes.clear();
    state.kinds.clear();
    let mut active = 0usize;
    for e in obstacles.entries() {
        if let Some(tag) = e.as_obstacle().robot_tag() {
            if tag.id == req.id {
                continue;
            }
            if let Some(p) = tag.priority {
                if p < req.priority {
                    continue;
                }
            }
        }
        active += 1;
        state.kinds.push(e.as_obstacle().kind());
    }
    for k in 0..n_steps {
        let t = k as f64 * params.collision_step;
        for e in obstacles.entries() {
            if let Some(tag) = e.as_obstacle().robot_tag() {
                if tag.id == req.id || tag.priority.is_some_and(|p| p < req.priority) {
                    continue;
                }
            }
            state.shapes.push(e.shape_at(t));
        }
    }

    let mut ctx = Ctx {
        params,
        shapes: &state.shapes,
        kinds: &state.kinds,
        n_obstacles: active,
        n_steps,
        dest,
        limits: req.limits,
        counters: PlanCounters::default(),
    };
    let debug = req.debug;
    let debug_rec = &mut state.debug;
    let mut record = |r: &Rated| {
        if debug {
            debug_rec.push(DebugCandidate {
                kind: r.kind,
                intermediate_destination: r.intermediate.unwrap_or(dest),
                t_switch: r.trajectory.t_switch(),
                penalty: r.penalty,
                collision: r.collision,
            });
        }
    };

    // Section 2.3: the direct trajectory first.
    let direct_traj = Traj2d::new(start_pos, start_vel, dest, req.limits)?;
    ctx.counters.trajectories_generated += 1;
    ctx.counters.candidates += 1;
    let direct = Composed2d::single(direct_traj);
    let (pen, info) = ctx.rate(&direct, debug);
    let direct = Rated {
        trajectory: direct,
        kind: CandidateKind::Direct,
        intermediate: None,
        penalty: pen,
        collision: info,
    };
    record(&direct);

    let chosen = if direct.collision_free() {
        direct
    } else {
        // Section 2.4: intermediate destinations.
        let mut best = direct;
        let dir = {
            let d = dest - start_pos;
            let l = d.length();
            if l > 1e-9 {
                d / l
            } else {
                DVec2::X
            }
        };
        let n = params.num_intermediate_destinations();
        let mut rng =
            rand_chacha::ChaCha8Rng::seed_from_u64(params.random_seed.wrapping_add(state.calls));
        for i in 0..n {
            let p = match params.sampling {
                Sampling::Systematic => {
                    let ia = i % params.num_angles as usize;
                    let id = i / params.num_angles as usize;
                    // 0, +1, -1, +2, -2, ... angle steps
                    let m = (ia as f64 / 2.0).ceil();
                    let sign = if ia % 2 == 1 { 1.0 } else { -1.0 };
                    let angle = sign * m * params.angle_step;
                    let dist = params.distance_offset + id as f64 * params.distance_step;
                    start_pos + DVec2::from_angle(angle).rotate(dir) * dist
                }
                Sampling::Random => {
                    let r_max = params.distance_offset
                        + (params.num_distances.max(1) - 1) as f64 * params.distance_step;
                    let angle: f64 = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
                    let dist: f64 = rng
                        .random_range(params.distance_offset..=r_max.max(params.distance_offset));
                    start_pos + DVec2::from_angle(angle) * dist
                }
            };
            if let Some(r) = along_intermediate(
                &mut ctx,
                start_pos,
                start_vel,
                p,
                params.switch_step,
                CandidateKind::Sampled,
                best.penalty.total,
                &mut record,
            )? {
                if r.penalty.total < best.penalty.total {
                    best = r;
                }
            }
        }
        // Hysteresis: the previous intermediate destination with a finer step.
        if let Some(prev) = state.previous_intermediate {
            if let Some(r) = along_intermediate(
                &mut ctx,
                start_pos,
                start_vel,
                prev,
                params.hysteresis_step,
                CandidateKind::Previous,
                f64::INFINITY,
                &mut record,
            )? {
                if best.penalty.total + params.hysteresis_bonus >= r.penalty.total {
                    best = r;
                }
            }
        }
        best
    };

    let safety = safety_verdict(params, &chosen, start_vel, req.limits);
    state.previous_intermediate = chosen.intermediate;
    state.previous = Some(Previous {
        trajectory: chosen.trajectory,
        time: req.time,
    });
    Ok(PlanResult {
        trajectory: chosen.trajectory,
        kind: chosen.kind,
        intermediate_destination: chosen.intermediate,
        t_switch: chosen.trajectory.t_switch(),
        dest,
        start_pos,
        start_vel,
        state_reset,
        penalty: chosen.penalty,
        collision: chosen.collision,
        safety,
        counters: ctx.counters,
    })
}

/// Steps the switch time along the trajectory to `p` and returns the best combination,
/// stopping at the first collision-free one (section 2.4).
#[allow(clippy::too_many_arguments)]
fn along_intermediate(
    ctx: &mut Ctx<'_>,
    start_pos: DVec2,
    start_vel: DVec2,
    p: DVec2,
    switch_step: f64,
    kind: CandidateKind,
    _bound: f64,
    record: &mut impl FnMut(&Rated),
) -> Result<Option<Rated>, PlanError> {
    let first = Traj2d::new(start_pos, start_vel, p, ctx.limits)?;
    ctx.counters.trajectories_generated += 1;
    let t1 = first.total_time();
    let mut best: Option<Rated> = None;
    let mut j = 1usize;
    loop {
        let t_s = j as f64 * switch_step;
        if t_s > t1 + 1e-9 {
            break;
        }
        let traj = Composed2d::new(first, t_s, ctx.dest, ctx.limits)?;
        ctx.counters.trajectories_generated += 1;
        ctx.counters.candidates += 1;
        let (pen, info) = ctx.rate(&traj, false);
        let r = Rated {
            trajectory: traj,
            kind,
            intermediate: Some(p),
            penalty: pen,
            collision: info,
        };
        record(&r);
        if best.is_none_or(|b| r.penalty.total < b.penalty.total) {
            best = Some(r);
        }
        if r.collision_free() {
            break;
        }
        j += 1;
    }
    Ok(best)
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

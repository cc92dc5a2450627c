//! One planning call (sections 2.3, 2.4, 2.6) in its steps: the start state, the
//! destination, the obstacles at the collision steps, the direct trajectory, and when it
//! collides the previous intermediate destination (hysteresis) and new ones; then the
//! chosen trajectory with its safety verdict.
//!
//! Speed without changing the result:
//! * obstacle shapes are sampled once per call at the collision steps (t = 0, 0.1, ... 3 s)
//!   into buffers owned by the planner, the circles of a team call once for the team
//!   (read through the robot's mask); circles are tested by squared distance
//!   ([`crate::obstacle_samples`]);
//! * per candidate and window of steps, only obstacles whose bounding box over that window
//!   meets the candidate's bounding box over that window are tested;
//! * a candidate whose penalty has a lower bound ([`crate::penalty::penalty_lower_bound`])
//!   not below the best penalty it would have to beat is not generated or stepped; it can
//!   never be chosen. Whether it is collision-free matters only for "stop stepping along
//!   this intermediate destination", and is checked lazily when a later switch time of the
//!   same intermediate destination could still win;
//! * stepping stops at the first intermediate collision: then every penalty term is known;
//! * the collisions of the first trajectory's steps before the switch time are shared by
//!   all switch times of one intermediate destination, and the start step by all
//!   candidates ([`crate::rating`]).

use crate::border::{allowed_area, point_excursion};
use crate::destination::{destination_clear, project_destination};
use crate::global;
use crate::intermediate::{
    first_trajectories, intermediate_destination, FirstBatch, SwitchGrid, PRUNE_EPS,
};
use crate::obstacle_samples::SampledObstacles;
use crate::penalty::{continuation_penalty, grace_start};
use crate::rating::{RatedCandidate, Rater, Scratch};
use crate::safety::safety_verdict;
use crate::state::{PreviousPlan, State};
use crate::{CandidateKind, ObstacleSet, PlanError, PlanRequest, PlanResult, PlannerParams};
use glam::DVec2;
use rand::SeedableRng;
use sslplan_trajectory::{Composed2d, Traj2d, LANES};

fn check(name: &'static str, value: f64) -> Result<(), PlanError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(PlanError::NonFinite { name, value })
    }
}

/// Rejects NaN or infinite request values and invalid limits.
fn check_request(req: &PlanRequest) -> Result<(), PlanError> {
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
    Ok(())
}

/// What the previous call leaves for this one's hysteresis (section 2.3).
#[derive(Debug, Clone, Copy)]
struct Hysteresis {
    /// The previous intermediate destination (m).
    previous_intermediate: Option<DVec2>,
    /// The previous switch time as seen from now (s): the finer grid runs through it.
    previous_switch: Option<f64>,
    /// The direct trajectory continues the previous plan (that plan was direct or its
    /// switch time has passed, and the state was not reset), so it gets the grace (ours).
    direct_continues: bool,
    /// Where the continuation's grace starts (s).
    grace_start: f64,
}

impl Hysteresis {
    fn of(params: &PlannerParams, state: &State, req: &PlanRequest, reset: bool) -> Self {
        let previous_switch = state.previous_switch_from_now(req);
        let direct_continues = params.direct_continuation_grace
            && !reset
            && match (state.previous, previous_switch) {
                (Some(prev), Some(a)) => prev.trajectory.second().is_none() || a <= 1e-9,
                _ => false,
            };
        Hysteresis {
            previous_intermediate: state.previous_intermediate,
            previous_switch,
            direct_continues,
            grace_start: grace_start(params, state.previous_graced && !reset),
        }
    }
}

pub(crate) fn plan(
    params: &PlannerParams,
    state: &mut State,
    req: &PlanRequest,
    obstacles: &ObstacleSet,
) -> Result<PlanResult, PlanError> {
    check_request(req)?;
    state.calls += 1;
    state.global.reserve();
    state.debug.clear();
    let start = state.assumed_start(params, req);
    let dest = project_destination(req, obstacles, params.destination_clearance);
    state
        .sampled
        .sample(params, req, obstacles, (start.pos, start.vel))?;
    let sampled = state.sampled.view(obstacles);
    state.scratch.prepare(&sampled);
    let hysteresis = Hysteresis::of(params, state, req, start.reset);
    let calls = state.calls;

    // Section 2.3: the direct trajectory first.
    let direct_traj = Traj2d::new(start.pos, start.vel, dest, req.limits)?;
    // Traj2d::new scales a start speed slightly above vmax down; use what it used.
    let start_vel = direct_traj.velocity(0.0);
    let mut rater = Rater {
        params,
        sampled: &sampled,
        scratch: &mut state.scratch,
        debug: req.debug.then_some(&mut state.debug),
        dest,
        limits: req.limits,
        start_pos: start.pos,
        start_vel,
        first: direct_traj,
        prune: !req.debug,
        bound_valid: start_vel.length() <= req.limits.vmax + 1e-6,
        dest_clear: destination_clear(params, &sampled, dest, req.limits),
        grace_start: hysteresis.grace_start,
        border: allowed_area(obstacles).map(|a| (a, point_excursion(start.pos, a))),
        counters: Default::default(),
    };
    let direct = rate_direct(&mut rater, direct_traj, hysteresis.direct_continues);
    let (chosen, end) = choose(
        &mut rater,
        &mut state.global,
        (req, obstacles),
        direct,
        &hysteresis,
        calls,
    )?;
    let counters = rater.counters;

    // The chosen trajectory, generated again from the same inputs (deterministic).
    let trajectory = match chosen.intermediate {
        None if end == dest => Composed2d::single(direct_traj),
        None => Composed2d::single(Traj2d::new(start.pos, start_vel, end, req.limits)?),
        Some(p) => {
            let first = Traj2d::new(start.pos, start_vel, p, req.limits)?;
            Composed2d::new(first, chosen.t_switch, end, req.limits)?
        }
    };
    let safety = if state.sampled.n_neglected > 0 {
        let every = (&mut state.sampled_every_robot, &mut state.scratch);
        verdict_with_every_robot(params, every, req, obstacles, &chosen, &trajectory, dest)?
    } else {
        let limits = req.limits;
        safety_verdict(
            params,
            &chosen,
            &trajectory,
            &sampled,
            (start_vel, limits),
            false,
        )
    };
    state.previous_intermediate = chosen.intermediate;
    state.previous_graced = chosen.compared_penalty < chosen.penalty.total;
    state.previous = Some(PreviousPlan {
        trajectory,
        time: req.time,
        slowed: !matches!(safety, crate::Safety::Free),
    });
    Ok(PlanResult {
        trajectory,
        kind: chosen.kind,
        intermediate_destination: chosen.intermediate,
        t_switch: trajectory.t_switch(),
        dest: end,
        start_pos: start.pos,
        start_vel,
        state_reset: start.reset,
        penalty: chosen.penalty,
        collision: chosen.collision,
        safety,
        counters,
    })
}

/// The safety verdict (section 2.6) on the chosen `trajectory` when the priority map
/// neglected some of our robots in the choice of path: the robots it neglected count again
/// (the trajectory is stepped once more against every robot but the planning one, through
/// a second mask over the team's shared circles or samples of its own), so that a robot of
/// higher priority still slows down or brakes for a lower one that did not get out of its
/// way. The priority map decides who gives way, never who may drive into whom. Against a
/// robot that only this check sees, the closing-speed brake holds as against a moving
/// opponent ([`crate::safety`]): the lower robot's plan is known and may not dodge in time.
fn verdict_with_every_robot(
    params: &PlannerParams,
    (every, scratch): (&mut SampledObstacles, &mut Scratch),
    req: &PlanRequest,
    obstacles: &ObstacleSet,
    chosen: &RatedCandidate,
    trajectory: &Composed2d,
    dest: DVec2,
) -> Result<crate::Safety, PlanError> {
    every.sample_all_robots(params, req, obstacles)?;
    let sampled = every.view(obstacles);
    scratch.prepare(&sampled);
    let start_vel = trajectory.velocity(0.0);
    let mut rater = Rater {
        params,
        sampled: &sampled,
        scratch,
        debug: None,
        dest,
        limits: req.limits,
        start_pos: trajectory.position(0.0),
        start_vel,
        first: *trajectory.first(),
        prune: false,
        bound_valid: false,
        dest_clear: destination_clear(params, &sampled, dest, req.limits),
        grace_start: 0.0,
        border: None,
        counters: Default::default(),
    };
    let (_, collision) = rater.rate(trajectory, 0);
    let judged = RatedCandidate {
        collision,
        ..*chosen
    };
    Ok(safety_verdict(
        params,
        &judged,
        trajectory,
        &sampled,
        (start_vel, req.limits),
        true,
    ))
}

/// The chosen candidate and where its trajectory ends (m): the direct trajectory when it
/// is free, else the search of sections 2.3 and 2.4, then the global path (ours,
/// [`crate::global`]) when they leave no way. A collision-free choice of the search whose
/// whole trajectory stays clear of the standing obstacles ends the global path.
fn choose(
    rater: &mut Rater,
    global: &mut global::GlobalPlanner,
    (req, obstacles): (&PlanRequest, &ObstacleSet),
    direct: RatedCandidate,
    hysteresis: &Hysteresis,
    calls: u64,
) -> Result<(RatedCandidate, DVec2), PlanError> {
    // Following the global path on free candidates for a while: fewer angles (ours).
    let angles = if global.active && global.free_calls >= global::SETTLED_CALLS {
        rater.params.global_follow_angles as usize
    } else {
        0
    };
    let normal = if direct.collision_free() {
        direct
    } else {
        search_intermediates(rater, direct, hysteresis, calls, angles)?
    };
    global.begin_call(rater.params.max_grid_cells_per_call);
    if global.active && global::clear_way(rater, global, req, obstacles, &normal)? {
        global.leave();
        return Ok((normal, rater.dest));
    }
    let chosen = global::escape(rater, global, req, obstacles, normal);
    rater.counters.grid_cells_expanded = global.cells_expanded;
    rater.counters.grid_cap_hit = global.cells_cap_hit;
    chosen
}

/// Rates the direct trajectory (section 2.3), compared with the hysteresis grace when it
/// continues the previous plan (ours).
fn rate_direct(rater: &mut Rater, direct_traj: Traj2d, continues: bool) -> RatedCandidate {
    rater.counters.trajectories_generated += 1;
    rater.counters.candidates += 1;
    let direct = Composed2d::single(direct_traj);
    let (penalty, collision) = rater.rate(&direct, 0);
    let compared_penalty = if continues {
        continuation_penalty(rater.params, rater.grace_start, &penalty, &collision)
    } else {
        penalty.total
    };
    let r = RatedCandidate {
        t_switch: direct.t_switch(),
        compared_penalty,
        kind: CandidateKind::Direct,
        intermediate: None,
        penalty,
        collision,
    };
    rater.record(&r);
    r
}

/// Sections 2.3 and 2.4 when the direct trajectory collides: the previous intermediate
/// destination on the finer grid, then new ones; a new candidate replaces the previous
/// one only when better by more than the hysteresis bonus.
fn search_intermediates(
    rater: &mut Rater,
    direct: RatedCandidate,
    hysteresis: &Hysteresis,
    calls: u64,
    angles: usize,
) -> Result<RatedCandidate, PlanError> {
    let bonus = rater.params.hysteresis_bonus;
    let previous = rate_previous_destination(rater, &direct, hysteresis)?;
    let best_new = rate_new_destinations(rater, direct, previous, calls, angles)?;
    Ok(match previous {
        Some(prev) if best_new.compared_penalty + bonus >= prev.compared_penalty => prev,
        _ => best_new,
    })
}

/// Hysteresis: the previous intermediate destination with the finer switch step, on the
/// grid through the previous switch time (so that the previous plan itself is one of the
/// candidates). It is only chosen when not worse than the new best plus the bonus, and the
/// new best is at most the direct penalty, so combinations above that need no stepping.
fn rate_previous_destination(
    rater: &mut Rater,
    direct: &RatedCandidate,
    hysteresis: &Hysteresis,
) -> Result<Option<RatedCandidate>, PlanError> {
    let mut previous = None;
    if let Some(p) = hysteresis.previous_intermediate {
        let limit = direct.compared_penalty + rater.params.hysteresis_bonus;
        let grid = SwitchGrid {
            step: rater.params.hysteresis_step,
            anchor: hysteresis.previous_switch,
            stop_at_free: false,
            kind: CandidateKind::Previous,
        };
        rater.along_intermediate(
            p,
            grid,
            &mut previous,
            &|b: &Option<RatedCandidate>| match b {
                Some(b) => b.compared_penalty.min(limit + PRUNE_EPS * 2.0),
                None => limit + PRUNE_EPS * 2.0,
            },
        )?;
    }
    Ok(previous)
}

/// Section 2.4: new intermediate destinations. A new candidate is only chosen when below
/// both the best new one so far (the direct one to begin with) and the previous one minus
/// the bonus. With `angles` above 0, systematic destinations of that angle index or more
/// are skipped ([`PlannerParams::global_follow_angles`]).
fn rate_new_destinations(
    rater: &mut Rater,
    direct: RatedCandidate,
    previous: Option<RatedCandidate>,
    calls: u64,
    angles: usize,
) -> Result<RatedCandidate, PlanError> {
    let params = rater.params;
    let prev_limit = previous.map_or(f64::INFINITY, |r| {
        r.compared_penalty - params.hysteresis_bonus
    });
    let mut best_new = Some(direct);
    let dir = {
        let d = rater.dest - rater.start_pos;
        let l = d.length();
        if l > 1e-9 {
            d / l
        } else {
            DVec2::X
        }
    };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(params.random_seed.wrapping_add(calls));
    let to_beat = |b: &Option<RatedCandidate>| {
        b.map_or(f64::INFINITY, |b| b.compared_penalty)
            .min(prev_limit)
    };
    let grid = SwitchGrid {
        step: params.switch_step,
        anchor: None,
        stop_at_free: true,
        kind: CandidateKind::Sampled,
    };
    let na = params.num_angles.max(1) as usize;
    let skip =
        |i: usize| angles > 0 && params.sampling == crate::Sampling::Systematic && i % na >= angles;
    let n = params.num_intermediate_destinations();
    // With the fast paths, the first trajectories of the next few destinations are
    // generated together (the same trajectories; the destinations in the same order, so
    // the random ones draw the same numbers).
    let mut batch = FirstBatch::default();
    let mut i_next = 0usize;
    for i in 0..n {
        if rater.counters.work_cap_hit {
            break;
        }
        if skip(i) {
            continue;
        }
        if !params.batched_stepping {
            let p = intermediate_destination(params, i, &mut rng, rater.start_pos, dir);
            rater.along_intermediate(p, grid, &mut best_new, &to_beat)?;
            continue;
        }
        if batch.next == batch.len {
            let mut points = [DVec2::ZERO; LANES];
            let mut m = 0;
            i_next = i_next.max(i);
            while m < LANES && i_next < n {
                if !skip(i_next) {
                    points[m] =
                        intermediate_destination(params, i_next, &mut rng, rater.start_pos, dir);
                    m += 1;
                }
                i_next += 1;
            }
            let (s0, v0, limits) = (rater.start_pos, rater.start_vel, rater.limits);
            first_trajectories(&mut batch, &points[..m], s0, v0, limits);
        }
        let (p, first) = (batch.points[batch.next], batch.firsts[batch.next]);
        batch.next += 1;
        rater.along_first_trajectory(p, first, grid, &mut best_new, &to_beat)?;
    }
    Ok(best_new.unwrap_or(direct))
}

//! Escaping a trap (ours): when the search of sections 2.3 and 2.4 chose a candidate that
//! collides, or one whose whole trajectory runs into a standing obstacle beyond the
//! lookahead while the way round is much longer than the straight line or the candidate
//! backs away from the destination (the hovering of the paper's planner), the robot
//! follows the global path: candidates through its first waypoint ending at its second
//! (or at the destination), rated like every other candidate, compared by their penalty
//! plus the rest of the path at full speed. The mode holds until the destination is in
//! sight on the grid, so the choice does not flip between frames; without any way the
//! robot holds at the reachable point nearest to the destination.

use super::GlobalPlanner;
use crate::destination::destination_clear;
use crate::intermediate::SwitchGrid;
use crate::rating::{RatedCandidate, Rater};
use crate::{CandidateKind, ObstacleSet, PlanError, PlanRequest};
use glam::DVec2;
use sslplan_trajectory::{Composed2d, Traj2d};

/// The global path takes over from a collision-free choice when it is longer than this
/// times the straight distance (a wall, a pocket).
const DETOUR_RATIO: f64 = 1.5;
/// Step of the test of a whole trajectory against the grid (s).
const TRAJECTORY_STEP: f64 = 0.05;

/// The chosen candidate and where its trajectory ends (m): `normal` and the destination
/// unless the global path takes over.
pub(crate) fn escape(
    rater: &mut Rater,
    global: &mut GlobalPlanner,
    req: &PlanRequest,
    obstacles: &ObstacleSet,
    normal: RatedCandidate,
) -> Result<(RatedCandidate, DVec2), PlanError> {
    let dest = rater.dest;
    let free = normal.collision_free();
    // A start inside an obstacle is left by the search's front-collision rule (eq. (5)).
    let inside =
        normal.collision.front_collision_duration > 0.0 || normal.collision.always_colliding;
    if inside || (!global.active && free && normal.kind == CandidateKind::Direct) {
        return Ok((normal, dest));
    }
    global.build_grid(req, obstacles, rater.start_pos, dest);
    // A collision-free choice that stays clear of the standing obstacles is kept as is.
    if !global.active && free && !runs_into_standing(rater, global, &normal)? {
        return Ok((normal, dest));
    }
    let route = global.search(rater.start_pos, dest);
    if route.reaches && global.waypoints.len() <= 1 {
        global.active = false;
        global.previous_waypoint = None;
        return Ok((normal, dest));
    }
    let straight = rater.start_pos.distance(dest);
    // Trapped: no way, a long way round, or backing away (the intermediate destination
    // lies behind the robot) from a plan that runs into a standing obstacle.
    let backs_away = normal
        .intermediate
        .is_some_and(|p| (p - rater.start_pos).dot(dest - rater.start_pos) < 0.0);
    // Only a real trap: without a free candidate in a crowd the search's choice stands.
    // No way and backing away count only when no candidate is free: in a crowd a free
    // candidate is the search working, not a trap (`random`, where the coarse grid closes
    // gaps the search passes).
    let strong =
        route.length > DETOUR_RATIO * straight || (!free && (!route.reaches || backs_away));
    if !global.active && !strong {
        return Ok((normal, dest));
    }
    global.active = global.active || strong;
    let best = global_candidate(rater, global)?;
    rater.dest = dest;
    match best {
        Some((cand, end))
            if cand.collision_free() || cand.compared_penalty < normal.compared_penalty =>
        {
            global.previous_waypoint = cand.intermediate;
            Ok((cand, end))
        }
        _ => {
            global.previous_waypoint = None;
            Ok((normal, dest))
        }
    }
}

/// Whether the whole trajectory of `c` (beyond the lookahead too) enters a standing
/// obstacle of the grid.
fn runs_into_standing(
    rater: &Rater,
    global: &GlobalPlanner,
    c: &RatedCandidate,
) -> Result<bool, PlanError> {
    let first_to = c.intermediate.unwrap_or(rater.dest);
    let first = Traj2d::new(rater.start_pos, rater.start_vel, first_to, rater.limits)?;
    let traj = match c.intermediate {
        None => Composed2d::single(first),
        Some(_) => Composed2d::new(first, c.t_switch, rater.dest, rater.limits)?,
    };
    let n = (traj.total_time() / TRAJECTORY_STEP).ceil().min(2000.0) as usize;
    Ok((0..=n).any(|k| {
        global
            .grid
            .clearance_at(traj.position(k as f64 * TRAJECTORY_STEP))
            < 0.0
    }))
}

/// The best global candidate with its end (m) and compared penalty including the rest of
/// the path (s): through waypoint 1 ending at waypoint 2, or straight to waypoint 1.
fn global_candidate(
    rater: &mut Rater,
    global: &GlobalPlanner,
) -> Result<Option<(RatedCandidate, DVec2)>, PlanError> {
    let w = &global.waypoints;
    let vmax = rater.limits.vmax;
    let mut best: Option<(RatedCandidate, DVec2)> = None;
    let mut keep = |c: RatedCandidate, end: DVec2, rest: f64| {
        let c = RatedCandidate {
            compared_penalty: c.penalty.total + rest / vmax,
            ..c
        };
        if best.is_none_or(|(b, _)| c.compared_penalty < b.compared_penalty) {
            best = Some((c, end));
        }
    };
    let Some(&w1) = w.first() else {
        // No way and no better point: hold where the robot is.
        let here = rater.start_pos;
        let c = rate_straight(rater, here)?;
        return Ok(Some((c, here)));
    };
    if let Some(&w2) = w.get(1) {
        let w1 = global.keep_waypoint(rater.start_pos, w1, w2);
        set_end(rater, w2);
        let grid = SwitchGrid {
            step: rater.params.switch_step,
            anchor: None,
            stop_at_free: true,
            kind: CandidateKind::Global,
        };
        let mut through: Option<RatedCandidate> = None;
        rater.along_intermediate(w1, grid, &mut through, &|_| f64::INFINITY)?;
        if let Some(c) = through {
            keep(c, w2, global.remaining_from(1));
        }
    }
    if rater.work_left_for(1) {
        let c = rate_straight(rater, w1)?;
        keep(c, w1, global.remaining_from(0));
    }
    Ok(best)
}

/// Makes `end` the point the candidates end at.
fn set_end(rater: &mut Rater, end: DVec2) {
    rater.dest = end;
    rater.dest_clear = destination_clear(rater.params, rater.sampled, end, rater.limits);
}

/// Rates the trajectory straight to `end` (m).
fn rate_straight(rater: &mut Rater, end: DVec2) -> Result<RatedCandidate, PlanError> {
    set_end(rater, end);
    let traj = Composed2d::single(Traj2d::new(
        rater.start_pos,
        rater.start_vel,
        end,
        rater.limits,
    )?);
    rater.counters.trajectories_generated += 1;
    rater.counters.candidates += 1;
    let (penalty, collision) = rater.rate(&traj, 0);
    let r = RatedCandidate {
        t_switch: traj.t_switch(),
        compared_penalty: penalty.total,
        kind: CandidateKind::Global,
        intermediate: None,
        penalty,
        collision,
    };
    rater.record(&r);
    Ok(r)
}

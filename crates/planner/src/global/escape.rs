//! Escaping a trap (ours): when the search of sections 2.3 and 2.4 chose a candidate that
//! collides, or one whose whole trajectory runs into a standing obstacle beyond the
//! lookahead while the way round is much longer than the straight line or the candidate
//! backs away from the destination (the hovering of the paper's planner), the robot
//! follows the global path: two-part candidates through its first waypoint to the
//! destination (section 2.4's candidates with the waypoint as intermediate destination),
//! rated like every other. The mode holds until the destination is in sight on the grid,
//! so the choice does not flip between frames; without any way the robot holds at the
//! reachable point nearest to the destination, which becomes the destination used.

use super::grid::inside_standing;
use super::GlobalPlanner;
use crate::destination::destination_clear;
use crate::intermediate::SwitchGrid;
use crate::obstacle::Shape;
use crate::rating::{RatedCandidate, Rater};
use crate::{CandidateKind, ObstacleSet, PlanError, PlanRequest};
use glam::DVec2;
use sslplan_trajectory::{Composed2d, Traj2d};

/// The global path takes over from a collision-free choice when it is longer than this
/// times the straight distance (a wall, a pocket).
const DETOUR_RATIO: f64 = 1.5;
/// Consecutive calls of backing away from a standing obstacle without a free candidate
/// that make a trap (at 100 Hz, 0.2 s): in `random` a crowd makes the search back away for
/// a few frames only.
const BACKING_CALLS: u32 = 20;

/// Step of the test of a whole trajectory against the grid (s).
const TRAJECTORY_STEP: f64 = 0.05;

/// The chosen candidate and where its trajectory ends (m): `normal` and the destination
/// unless the global path takes over. A global candidate ends at the destination too (its
/// waypoint is only the intermediate destination); only without any way does it end at
/// the reachable point nearest to the destination, which then is the destination used.
pub(crate) fn escape(
    rater: &mut Rater,
    global: &mut GlobalPlanner,
    req: &PlanRequest,
    obstacles: &ObstacleSet,
    normal: RatedCandidate,
) -> Result<(RatedCandidate, DVec2), PlanError> {
    let dest = rater.dest;
    let free_calls = std::mem::take(&mut global.free_calls);
    let free = normal.collision_free();
    // Backing away (the intermediate destination lies behind the robot) without a free
    // candidate, from a standing obstacle, counted over consecutive calls: hovering, not a
    // crowd's first frames, nor robots crossing, which the grid of standing obstacles
    // cannot show a way round.
    let backs_away = !free
        && !normal.collision.first_collision_moving
        && normal
            .intermediate
            .is_some_and(|p| (p - rater.start_pos).dot(dest - rater.start_pos) < 0.0);
    global.backing_calls = if backs_away {
        global.backing_calls.saturating_add(1)
    } else {
        0
    };
    // A start inside an obstacle is left by the search's front-collision rule (eq. (5)).
    let inside =
        normal.collision.front_collision_duration > 0.0 || normal.collision.always_colliding;
    if inside || (!global.active && free && normal.kind == CandidateKind::Direct) {
        return Ok((normal, dest));
    }
    // A collision-free choice whose whole trajectory stays out of the standing obstacles
    // (exactly, not on the grid, which closes gaps the search passes) is kept as is.
    if !global.active
        && free
        && !runs_into_standing(rater, global.standing(req, obstacles), &normal)?
    {
        return Ok((normal, dest));
    }
    global.build_grid(req, obstacles, rater.start_pos, dest);
    let route = global.search(rater.start_pos, dest);
    if route.pending {
        // Out of grid cells this call, and no route so far (the cap): the search's choice.
        return Ok((normal, dest));
    }
    if route.reaches && global.waypoints.len() <= 1 {
        global.leave();
        return Ok((normal, dest));
    }
    let straight = rater.start_pos.distance(dest);
    // Trapped: a long way round, no way without a free candidate (in a crowd a free
    // candidate is the search working), or hovering for a while.
    let strong = route.length > DETOUR_RATIO * straight
        || (!free && !route.reaches)
        || global.backing_calls >= BACKING_CALLS;
    if !global.active && !strong {
        return Ok((normal, dest));
    }
    global.active = global.active || strong;
    let dest_clear = rater.dest_clear;
    let best = global_candidate(rater, global, route.reaches)?;
    rater.dest = dest;
    rater.dest_clear = dest_clear;
    match best {
        Some((cand, end))
            if cand.collision_free()
                || leads_on(&cand)
                || cand.compared_penalty < normal.compared_penalty =>
        {
            global.previous_waypoint = cand.intermediate;
            if cand.kind == CandidateKind::Global && (cand.collision_free() || leads_on(&cand)) {
                global.free_calls = free_calls.saturating_add(1);
            }
            Ok((cand, end))
        }
        _ => {
            global.previous_waypoint = None;
            Ok((normal, dest))
        }
    }
}

/// Whether `c` is collision-free and its whole trajectory stays out of the standing
/// obstacles: the robot following the global path leaves it for such a choice.
pub(crate) fn clear_way(
    rater: &Rater,
    global: &mut GlobalPlanner,
    req: &PlanRequest,
    obstacles: &ObstacleSet,
    c: &RatedCandidate,
) -> Result<bool, PlanError> {
    Ok(c.collision_free() && !runs_into_standing(rater, global.standing(req, obstacles), c)?)
}

/// Whether a global candidate collides only after its switch time: the part the robot
/// drives before it reaches the waypoint (and plans again from there) is free.
fn leads_on(c: &RatedCandidate) -> bool {
    c.intermediate.is_some()
        && c.collision.front_collision_duration == 0.0
        && c.collision
            .first_collision_time
            .is_some_and(|t| t > c.t_switch)
}

/// Whether the whole trajectory of `c` (beyond the lookahead too) enters a standing
/// obstacle.
fn runs_into_standing(
    rater: &Rater,
    standing: &[Shape],
    c: &RatedCandidate,
) -> Result<bool, PlanError> {
    let first_to = c.intermediate.unwrap_or(rater.dest);
    let first = Traj2d::new(rater.start_pos, rater.start_vel, first_to, rater.limits)?;
    let traj = match c.intermediate {
        None => Composed2d::single(first),
        Some(_) => Composed2d::new(first, c.t_switch, rater.dest, rater.limits)?,
    };
    let n = (traj.total_time() / TRAJECTORY_STEP).ceil().min(2000.0) as usize;
    Ok((0..=n).any(|k| inside_standing(standing, traj.position(k as f64 * TRAJECTORY_STEP))))
}

/// The best global candidate with its end (m): through the first waypoint to the
/// destination; without a way, to the reachable point nearest to it (through the first
/// waypoint when it is not that point).
fn global_candidate(
    rater: &mut Rater,
    global: &GlobalPlanner,
    reaches: bool,
) -> Result<Option<(RatedCandidate, DVec2)>, PlanError> {
    let w = &global.waypoints;
    let (Some(&w1), Some(&last)) = (w.first(), w.last()) else {
        // No way and no better point: hold where the robot is.
        let here = rater.start_pos;
        let c = rate_straight(rater, here)?;
        return Ok(Some((c, here)));
    };
    let end = if reaches { rater.dest } else { last };
    if w.len() == 1 {
        return Ok(Some((rate_straight(rater, end)?, end)));
    }
    let w1 = global.keep_waypoint(rater.start_pos, w1, w[1]);
    set_end(rater, end);
    let grid = SwitchGrid {
        step: rater.params.switch_step,
        anchor: None,
        stop_at_free: true,
        kind: CandidateKind::Global,
    };
    let mut through: Option<RatedCandidate> = None;
    rater.along_intermediate(w1, grid, &mut through, &|_| f64::INFINITY)?;
    Ok(through.map(|c| (c, end)))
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

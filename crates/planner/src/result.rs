//! What a planning call returns: the chosen trajectory with its penalty terms, collision
//! stepping, safety verdict and counters, and the debug record of every candidate.

use crate::ObstacleKind;
use glam::DVec2;
use sslplan_trajectory::Composed2d;

/// The penalty terms of one candidate, equations (1) to (6) (s, and m for eq. (3)).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[non_exhaustive]
pub struct Penalty {
    /// Eq. (1): total trajectory time (s).
    pub total_time: f64,
    /// Eq. (2): fixed penalty when a collision is present (s).
    pub collision: f64,
    /// Eq. (3): distance between the position at the lookahead and the destination, when the
    /// total time is at least the lookahead (m).
    pub far_collision: f64,
    /// Eq. (4): lookahead minus the first collision time, for an intermediate collision (s).
    pub first_collision: f64,
    /// Eq. (5): 3 x the front collision duration, unless always colliding (s).
    pub front_collision: f64,
    /// Ours: the trajectory leaves the area of the field border obstacles by
    /// `excess` m more than its start: [`crate::PlannerParams::border_penalty`] times
    /// `1 + excess` (s); 0 when it stays. A present border crossing also counts as a
    /// collision (eq. (2)).
    pub border: f64,
    /// Eq. (6): the sum (with the border term).
    pub total: f64,
}

/// What collision stepping found on one candidate (section 2.3, 2.6).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[non_exhaustive]
pub struct CollisionInfo {
    /// Time of the first intermediate collision (s from the call), if any: a colliding step
    /// after the front collision that is not part of the back collision. The penalty of eq.
    /// (4) counts it from the first non-colliding step.
    pub first_collision_time: Option<f64>,
    /// Kind of the obstacle hit first (front or intermediate collision).
    pub first_collision_kind: Option<ObstacleKind>,
    /// The obstacle of the first intermediate collision moves (its position at the
    /// collision differs from its position now by more than 1 cm): a moving robot, the
    /// rolling ball. Such a collision is never committed to
    /// ([`PlannerParams::committed_moving_obstacles`]).
    pub first_collision_moving: bool,
    /// Duration of the collision at the front, while the start lies inside an obstacle (s).
    pub front_collision_duration: f64,
    /// Duration of the collision at the back, while the trajectory ends inside an obstacle
    /// within the lookahead (s). Measured, not penalized: every path ends there.
    pub back_collision_duration: f64,
    /// Every checked step collides.
    pub always_colliding: bool,
    /// Whether the candidate was stepped to the end (false when stepping stopped early
    /// because every penalty term was known).
    pub fully_stepped: bool,
}

/// The safety verdict on the chosen trajectory (section 2.6; the numbers are ours).
///
/// * The start lies inside an obstacle (a front collision, or every checked step collides)
///   and the trajectory does not lead out (every step collides, or its first collision step
///   lies deeper in an obstacle the start lies in than the start, against that obstacle as
///   it is then): [`Safety::EmergencyBrake`] above
///   [`PlannerParams::emergency_brake_speed`](crate::PlannerParams::emergency_brake_speed),
///   else [`Safety::ReduceSpeed`] to at most that speed (and at most the usual slow-down
///   limit), both with `time_to_collision` 0. So the robot never drives deeper into an
///   obstacle faster than that speed. A trajectory that leads out is judged by its
///   intermediate collision, as a start outside.
/// * An intermediate collision ([`CollisionInfo::first_collision_time`]) within
///   `emergency_brake_time` at a speed above `emergency_brake_speed`: the emergency brake;
///   within `slow_down_time` (robots, ball) or `slow_down_time_static` (others): a velocity
///   limit of `slow_down_factor * vmax`.
/// * Ours: an intermediate collision with a moving opponent whose closing speed (along the
///   line of centres one collision step before the contact) exceeds
///   `moving_brake_closing_speed`, while we approach it: the emergency brake at any speed
///   once the collision is no further than `excess / amax + moving_brake_margin`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Safety {
    /// No collision soon: drive the trajectory.
    Free,
    /// A collision is ahead: drive with this reduced velocity limit (m/s).
    ReduceSpeed {
        /// The reduced velocity limit (m/s).
        vmax: f64,
        /// Time to the collision (s).
        time_to_collision: f64,
        /// What would be hit.
        kind: ObstacleKind,
    },
    /// Too close and too fast: stop as fast as possible (the HALT command).
    EmergencyBrake {
        /// Time to the collision (s).
        time_to_collision: f64,
        /// What would be hit.
        kind: ObstacleKind,
    },
}

/// Counters of one planning call.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub struct PlanCounters {
    /// Trajectories generated (first and second parts, the direct one included).
    pub trajectories_generated: u32,
    /// Candidates rated (each a two-part trajectory, or the direct one).
    pub candidates: u32,
    /// Candidates skipped without being generated because a lower bound of their penalty
    /// reached the best penalty they would have to beat: their switch time plus a lower
    /// bound of the second part's time (eq. (1)), plus eq. (2), (4) and (5) when the shared
    /// first part already collides before the switch.
    pub candidates_pruned: u32,
    /// Point-against-obstacle collision checks.
    pub collision_checks: u32,
    /// Time steps stepped over all candidates.
    pub steps: u32,
    /// The call reached [`crate::PlannerParams::max_trajectories_per_call`] and returned
    /// the best candidate rated until then.
    pub work_cap_hit: bool,
    /// Cells of the global path's grid closed by its searches (A* on the clearance
    /// grid of the trap rule, see the crate docs).
    pub grid_cells_expanded: u32,
    /// The global path's search reached [`crate::PlannerParams::max_grid_cells_per_call`]:
    /// it goes on from where it stopped in the next call, and this call used the route
    /// found before for the same destination, or, without one, the search's choice.
    pub grid_cap_hit: bool,
}

/// Which candidate a result or debug record entry is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CandidateKind {
    /// The direct trajectory to the destination.
    Direct,
    /// Through a newly sampled intermediate destination.
    Sampled,
    /// Through the previous frame's intermediate destination (hysteresis).
    Previous,
    /// Seeded by the global path when the sampled destinations leave no way (ours): a
    /// two-part candidate through the path's first waypoint to the destination, or, when
    /// there is no way, to the reachable point nearest to it (then [`PlanResult::dest`]).
    Global,
}

/// What a planning call returns.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct PlanResult {
    /// The chosen trajectory (starts at the assumed state, ends at rest at `dest`).
    pub trajectory: Composed2d,
    /// Which candidate it is.
    pub kind: CandidateKind,
    /// Its intermediate destination (m), `None` for the direct trajectory.
    pub intermediate_destination: Option<DVec2>,
    /// Its switch time (s); the total time for the direct trajectory.
    pub t_switch: f64,
    /// The destination used (m): the requested one, projected out of defense areas and
    /// into the field border obstacle; in a trap without any way, the reachable point
    /// nearest to it where the robot holds ([`CandidateKind::Global`]).
    pub dest: DVec2,
    /// The state the plan starts from (m, m/s): on the previous trajectory, or measured.
    pub start_pos: DVec2,
    /// Start velocity (m/s), see `start_pos`.
    pub start_vel: DVec2,
    /// Whether the assumed state was reset from the measurement this call.
    pub state_reset: bool,
    /// Penalty terms of eq. (1) to (6).
    pub penalty: Penalty,
    /// Collision stepping of the chosen trajectory.
    pub collision: CollisionInfo,
    /// Safety verdict (section 2.6).
    pub safety: Safety,
    /// Counters.
    pub counters: PlanCounters,
}

/// One rated candidate in the debug record (for figures 2 to 5).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct DebugCandidate {
    /// Which candidate.
    pub kind: CandidateKind,
    /// Intermediate destination (m); the destination for the direct one.
    pub intermediate_destination: DVec2,
    /// Switch time (s).
    pub t_switch: f64,
    /// Its penalty (exact: pruning is off while the debug record is on).
    pub penalty: Penalty,
    /// Its collision stepping.
    pub collision: CollisionInfo,
}

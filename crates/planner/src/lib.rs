//! The trajectory-sampling path planner of the design paper (sections 2.3 to 2.6).
//!
//! One [`Planner`] per robot holds its state from frame to frame (the previous trajectory
//! and intermediate destination, preallocated buffers). The obstacles of a frame live in an
//! [`ObstacleSet`], shared read-only (`Sync`) by all robots of a team, so they can plan in
//! parallel. A call of [`Planner::plan`] first tries the direct trajectory (section 2.3);
//! when it collides, it rates two-part trajectories through intermediate destinations
//! (section 2.4) against the time-dependent obstacles (section 2.5) by the penalty of
//! equations (1) to (6), keeps the previous intermediate destination unless a new one is
//! clearly better, and reports a safety verdict (section 2.6).
//!
//! ```
//! use sslplan_planner::obstacle::{OpponentObstacle, FieldBorderObstacle};
//! use sslplan_planner::{ObstacleSet, PlanRequest, Planner, PlannerParams};
//! use sslplan_world::{DVec2, Field, Limits};
//!
//! // The obstacles of this frame: the field border and an opponent right in the way.
//! let mut obstacles = ObstacleSet::new();
//! obstacles.push(FieldBorderObstacle::new(Field::DIVISION_A.playing_area(), 0.1));
//! obstacles.push(OpponentObstacle::new(DVec2::new(0.0, 0.0), DVec2::ZERO));
//!
//! // One planner per robot; one request per frame.
//! let mut planner = Planner::new(PlannerParams::default());
//! let limits = Limits::new(3.0, 3.0)?;
//! let req = PlanRequest::new(0, DVec2::new(-2.0, 0.0), DVec2::ZERO, DVec2::new(2.0, 0.0), limits)
//!     .at_time(0.0);
//! let result = planner.plan(&req, &obstacles)?;
//! // The chosen trajectory ends at the destination and does not hit the opponent.
//! assert!((result.trajectory.target() - DVec2::new(2.0, 0.0)).length() < 1e-6);
//! assert!(result.intermediate_destination.is_some());
//! assert!(result.collision.first_collision_time.is_none());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # How the paper's text is read here
//!
//! * Collision stepping (section 2.3): steps at `t = 0, 0.1, ...` up to the lookahead or the
//!   candidate's end, whichever comes first. The planning robot is a point; every obstacle
//!   includes its radius.
//! * Front and back collisions (section 2.6): the run of colliding steps from the start is
//!   the front collision (eq. (5)); the run reaching the end of a trajectory that ends
//!   within the lookahead is the back collision (destination inside an obstacle). The first
//!   collision of eq. (4) is the first colliding step after the front run that is not part
//!   of the back run, counted from the first free step. A collision is "present" (eq. (2))
//!   with a front collision, an intermediate one, or when every step collides; a back
//!   collision alone is reported ([`CollisionInfo::back_collision_duration`]) but not
//!   penalized, since every path to that destination ends in it. A destination a robot or
//!   the ball stands on never gets there: it is moved to the nearest free point first
//!   (ours, README "Blocked destinations").
//! * The field border is hard (ours): a candidate leaving the allowed area further than its
//!   start costs [`PlannerParams::border_penalty`] on top, more than any path inside.
//! * Intermediate destinations (section 2.4): switch times `0.2, 0.4, ...` while below the
//!   first trajectory's duration; stepping along one destination stops at its first
//!   collision-free combination.
//! * Hysteresis (section 2.3): the previous intermediate destination (kept as a field point)
//!   is rated on the finer switch grid (0.0625 s) laid through the previous switch time as
//!   seen from now, so that the continuation of the previous plan is one of its candidates,
//!   and on its whole grid (no stop at the first collision-free one). It is kept unless the
//!   best new candidate's penalty is lower by more than the bonus (0.15 s). A collision of
//!   the previous destination's candidate in the last 0.2 s of the lookahead does not
//!   count in that comparison ([`PlannerParams::previous_collision_grace`], ours). The
//!   direct trajectory gets the same grace when it is the continuation of the previous plan
//!   (that plan was direct, or its switch time has passed;
//!   [`PlannerParams::direct_continuation_grace`], ours): otherwise the kept plan loses the
//!   grace exactly when its second part takes over, and the robot brakes towards
//!   intermediate destinations beside it frame after frame. A grace of 0 or `false` gives
//!   the paper's comparison. Once a continuation with a graced collision has been chosen,
//!   the grace (without eq. (2), with eq. (4)) extends to collisions from 2.5 s on
//!   ([`PlannerParams::committed_collision_time`], ours), so the robot does not delay its
//!   plan frame after frame to keep a collision in the last 0.2 s of the lookahead (the
//!   "wait just short of an obstacle" fixed point, the cause of the slow random runs).
//!   This extension covers only collisions with obstacles at rest
//!   ([`PlannerParams::committed_moving_obstacles`], ours): a robot coming the other way
//!   closes a 2.5 s gap at both speeds (two crossing teams crashed with it).
//! * State (section 2.6): with [`PlanRequest::time`] set, the start state is the previous
//!   trajectory's state at the elapsed time, unless the measurement is more than 0.1 m or
//!   0.3 m/s off.
//! * Priority map (section 2.6): an own-robot obstacle marked planner-controlled with a
//!   priority ([`OwnRobotObstacle::with_priority`]) is neglected by planners of a higher
//!   priority ([`PlanRequest::priority`], by default the id) in the choice of path, so that
//!   the lower robot gives way. Own robots without a priority (standing, or driven by
//!   something else) are never neglected; nor is a lower robot the planning one could reach
//!   within the slow-down time (it has no time left to get out of the way, ours). The
//!   safety verdict of a plan that neglected some robot steps the chosen trajectory again
//!   against every robot and brakes by the closing speed for our moving robots as for
//!   opponents (ours): the map decides who gives way, never who may drive into whom.
//! * Safety (section 2.6 gives no numbers): a collision on the chosen trajectory within
//!   0.6 s (robots, ball; 0.3 s for static obstacles) reduces the velocity limit to half;
//!   within 0.2 s at more than 1 m/s it asks for the emergency brake ([`Safety`]). A start
//!   inside an obstacle counts as a collision now unless the trajectory leads out: when every
//!   step collides, or the first step goes deeper into an obstacle the start lies in, the
//!   robot brakes above 1 m/s and is held to at most 1 m/s below.
//! * Destinations inside a defense area or outside a field border obstacle are moved to the
//!   nearest allowed point ([`PlanResult::dest`]).
//! * Traps (ours, beyond the paper): when no candidate is collision-free, or the chosen one
//!   runs into a standing obstacle beyond the lookahead while backing away or while the way
//!   round is long, candidates through the first waypoint of a coarse global path (A* on a
//!   clearance grid of the standing obstacles) as intermediate destination take over
//!   ([`CandidateKind::Global`]; they end at the destination); with no way at all the robot
//!   holds at the reachable point nearest to the destination ([`PlanResult::dest`]).
//!
//! One addition, on by default: [`PlannerParams::swept_collision_check`] tests at each step
//! the motion since the previous step (relative to each moving circle) instead of the point
//! alone, so that nothing slips between two steps that lie 0.3 m apart at 3 m/s; `false`
//! gives the paper's point check.
//!
//! # Speed, without changing the result
//!
//! Obstacles are sampled once per call at the collision steps into buffers of the planner;
//! in a team call of several robots, the circle obstacles are sampled once for the whole
//! team into coordinate arrays (structure of arrays, with their boxes per window) that
//! every robot reads through a mask of the circles that count for it (not its own, not
//! the neglected ones). Circles are culled per window of eight steps by bounding boxes and
//! tested with squared distances, four at a time from the arrays. The first trajectories
//! of the intermediate destinations are generated four at a time
//! (`Traj2d::new_batch`, the same trajectories). A candidate is neither generated nor stepped when a lower bound of its
//! penalty (its switch time plus a physical lower bound of the second trajectory's time,
//! plus eq. (2), (4), (5) when the shared first trajectory already collides before the
//! switch) reaches the best penalty it would have to beat; the hysteresis rule tightens that
//! bound. Whether a skipped candidate was collision-free is checked only if a later switch
//! time of the same destination could still win. Stepping stops at the first intermediate
//! collision. With the debug record on nothing is skipped, and the tests check that both
//! give the same trajectory. Nothing allocates per call once the buffers have grown.
//!
//! Every call's work is bounded whatever the input: at most
//! [`PlannerParams::max_trajectories_per_call`] trajectories are generated and stepped
//! (the search then stops with the best candidate so far and sets
//! [`PlanCounters::work_cap_hit`]), at most [`MAX_STEPS`] steps per candidate and
//! [`MAX_SWITCH_TIMES`] switch times per intermediate destination.
//!
//! # Where to read what
//!
//! | paper | file |
//! |---|---|
//! | eq. (1) total time, (2) collision present, (3) far collision, (4) first collision, (5) front collision, (6) their sum | `penalty.rs` (`penalty_of`), with its lower bound (`penalty_lower_bound`, time bound in `bound.rs`) and the hysteresis comparison (`continuation_penalty`) |
//! | collision stepping (2.3): front, intermediate and back collision runs of a candidate | `rating.rs` (`Rater::rate`), one step in `stepping.rs` (`collision_at_step`) |
//! | obstacles at the collision steps, culling | `obstacle_samples.rs` |
//! | intermediate destinations and switch times (2.4) | `intermediate.rs` |
//! | direct trajectory first, hysteresis (2.3), the call's steps | `search.rs` (`plan`) |
//! | assumed start state (2.6) | `state.rs` |
//! | destination projection (2.6) | `destination.rs` |
//! | safety verdict (2.6) | `safety.rs` |
//! | traps (ours): global path on a clearance grid (A*), its waypoints as intermediate destinations | `global/` |
//! | time-dependent obstacles (2.5) | `obstacle/` |
//! | parameters, request, result, errors | `params.rs`, `request.rs`, `result.rs`, `error.rs` |

#![warn(missing_docs)]

// The README's Rust examples run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
mod readme_doctests {}

mod border;
mod bound;
mod destination;
mod error;
mod global;
mod intermediate;
pub mod obstacle;
mod obstacle_samples;
mod params;
mod penalty;
mod rating;
mod regenerate;
mod request;
mod result;
mod safety;
mod search;
mod state;
mod stepping;
pub mod team;

pub use error::PlanError;
pub use obstacle::{
    BallObstacle, BallRestrictionObstacle, CircleObstacle, DefenseAreaObstacle,
    FieldBorderObstacle, Obstacle, ObstacleEntry, ObstacleKind, ObstacleSet, OpponentObstacle,
    OwnRobotObstacle, RectObstacle, RobotTag, RuleZoneObstacle, Shape,
};
pub use params::{
    PlannerParams, Sampling, MAX_CIRCLE_OBSTACLES, MAX_INTERMEDIATES, MAX_STEPS, MAX_SWITCH_TIMES,
    MOVING_BRAKE_CLEARANCE_LIVE,
};
pub use regenerate::{brake_along, slow_along};
pub use request::{default_priority, PlanRequest};
pub use result::{
    CandidateKind, CollisionInfo, DebugCandidate, Penalty, PlanCounters, PlanResult, Safety,
};
pub use team::{MoveRequest, RobotPlan, TeamModel, TeamPlanError, TeamPlanner};

use glam::DVec2;
use sslplan_trajectory::Composed2d;

/// The per-robot planner: parameters, the state carried from frame to frame and
/// preallocated buffers. `Send`, so planners can run on a thread pool.
#[derive(Debug, Clone)]
pub struct Planner {
    params: PlannerParams,
    state: state::State,
}

impl Default for Planner {
    fn default() -> Self {
        Self::new(PlannerParams::default())
    }
}

impl Planner {
    /// A planner with the given parameters (validated on each call of [`Planner::plan`]).
    pub fn new(params: PlannerParams) -> Self {
        Planner {
            params,
            state: state::State::default(),
        }
    }

    /// The parameters.
    pub fn params(&self) -> &PlannerParams {
        &self.params
    }

    /// Forgets the previous trajectory and intermediate destination.
    pub fn reset(&mut self) {
        self.state.reset();
    }

    /// The intermediate destination kept for the hysteresis (m), if any.
    pub fn previous_intermediate_destination(&self) -> Option<DVec2> {
        self.state.previous_intermediate()
    }

    /// The trajectory of the previous call, if any.
    pub fn previous_trajectory(&self) -> Option<&Composed2d> {
        self.state.previous_trajectory()
    }

    /// The debug record of the last call made with `debug` set: every rated candidate.
    /// Empty otherwise.
    pub fn debug_candidates(&self) -> &[DebugCandidate] {
        self.state.debug_candidates()
    }

    /// Plans one frame: exactly one trajectory for `req` against `obstacles`.
    ///
    /// Errors: NaN or infinite position, velocity, destination or time, limits <= 0, or
    /// invalid parameters. Never returns a non-finite trajectory.
    pub fn plan(
        &mut self,
        req: &PlanRequest,
        obstacles: &ObstacleSet,
    ) -> Result<PlanResult, PlanError> {
        self.params.validate()?;
        search::plan(&self.params, &mut self.state, req, obstacles)
    }
}

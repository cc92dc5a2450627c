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
//!   penalized, since every path to that destination ends in it.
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
//!   priority ([`PlanRequest::priority`], by default the id). Own robots without a priority
//!   (standing, or driven by something else) are never neglected.
//! * Safety (section 2.6 gives no numbers): a collision on the chosen trajectory within
//!   0.6 s (robots, ball; 0.3 s for static obstacles) reduces the velocity limit to half;
//!   within 0.2 s at more than 1 m/s it asks for the emergency brake ([`Safety`]).
//! * Destinations inside a defense area or outside a field border obstacle are moved to the
//!   nearest allowed point ([`PlanResult::dest`]).
//!
//! One addition, on by default: [`PlannerParams::swept_collision_check`] tests at each step
//! the motion since the previous step (relative to each moving circle) instead of the point
//! alone, so that nothing slips between two steps that lie 0.3 m apart at 3 m/s; `false`
//! gives the paper's point check.
//!
//! # Speed, without changing the result
//!
//! Obstacles are sampled once per call at the collision steps into buffers of the planner;
//! circles are culled per window of eight steps by bounding boxes and tested with squared
//! distances. A candidate is neither generated nor stepped when a lower bound of its
//! penalty (its switch time plus a physical lower bound of the second trajectory's time,
//! plus eq. (2), (4), (5) when the shared first trajectory already collides before the
//! switch) reaches the best penalty it would have to beat; the hysteresis rule tightens that
//! bound. Whether a skipped candidate was collision-free is checked only if a later switch
//! time of the same destination could still win. Stepping stops at the first intermediate
//! collision. With the debug record on nothing is skipped, and the tests check that both
//! give the same trajectory. Nothing allocates per call once the buffers have grown.

#![warn(missing_docs)]

// The README's Rust examples run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
mod readme_doctests {}

mod bound;
pub mod obstacle;
mod regenerate;
mod search;
pub mod team;

pub use obstacle::{
    BallObstacle, BallRestrictionObstacle, CircleObstacle, DefenseAreaObstacle,
    FieldBorderObstacle, Obstacle, ObstacleEntry, ObstacleKind, ObstacleSet, OpponentObstacle,
    OwnRobotObstacle, RectObstacle, RobotTag, Shape,
};
pub use team::{MoveRequest, RobotPlan, TeamModel, TeamPlanError, TeamPlanner};

use glam::DVec2;
use sslplan_trajectory::{Composed2d, Limits, TrajError};
use sslplan_world::RobotId;

/// How intermediate destinations are generated (section 2.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sampling {
    /// On rings around the robot, relative to the direction to the destination: angles
    /// `0, ±angle_step, ±2 angle_step, ...` (`num_angles` of them) times distances
    /// `distance_offset + k * distance_step`, `k < num_distances` (figure 2).
    Systematic,
    /// The same number of points, uniformly random within the largest ring, from a ChaCha8
    /// generator seeded with `random_seed` and the call count (deterministic).
    Random,
}

/// Planner parameters; every default is the paper's where the paper gives a number, and
/// marked "ours" otherwise.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct PlannerParams {
    /// Collision lookahead t_cl (s), eq. (3) and (4). Default 3.0.
    pub collision_lookahead: f64,
    /// Step of the collision check along a candidate (s). Default 0.1.
    pub collision_step: f64,
    /// Test at each collision step the motion since the previous step (the segment, relative
    /// to each moving circle) instead of the point alone, so that nothing slips between two
    /// steps (0.3 m apart at 3 m/s). Ours; `false` gives the paper's point check. Default
    /// true.
    pub swept_collision_check: bool,
    /// Step of the switch time along the first trajectory (s). Default 0.2.
    pub switch_step: f64,
    /// Finer switch step for re-evaluating the previous intermediate destination
    /// (hysteresis, s). Default 0.0625.
    pub hysteresis_step: f64,
    /// The previous intermediate destination is kept unless the new best penalty is lower by
    /// more than this (s). Default 0.15.
    pub hysteresis_bonus: f64,
    /// Hysteresis (ours): a candidate through the previous intermediate destination whose
    /// only collision lies in the last this many seconds of the lookahead is compared
    /// without eq. (2) and (4) (its reported penalty stays eq. (6)). As the lookahead moves
    /// on with time it uncovers obstacles just behind the end of the previous plan's checked
    /// part; without this grace the continuation of the previous plan then loses 5 s at once
    /// and the robot keeps choosing plans that end their checked part just short of the
    /// obstacle, and stalls in crowds. After the paper's remark (section 2.3) that a
    /// collision far ahead is acceptable. 0 turns it off. Default 0.2.
    pub previous_collision_grace: f64,
    /// Hysteresis (ours): the direct trajectory, when it continues the previous plan (that
    /// plan was direct, or its switch time has passed and the state was not reset), is
    /// compared with the same grace as the previous intermediate destination's candidates
    /// ([`Self::previous_collision_grace`]). Without it, once the switch time of the kept
    /// plan has passed its continuation loses 5 s for a collision just uncovered at the end
    /// of the lookahead while the previous destination's candidates, which now have to turn
    /// back to a point beside the robot, keep the grace: the robot then brakes towards
    /// intermediate destinations right next to it frame after frame and crawls. `false` (or
    /// a grace of 0) gives the paper's comparison. Default true.
    pub direct_continuation_grace: bool,
    /// Hysteresis (ours): once a call has chosen a continuation of the previous plan whose
    /// collision was graced, the continuation keeps being compared without eq. (2) while its
    /// collision is at least this far ahead (s; eq. (4) then counts, so that the collision
    /// coming closer hands over smoothly to a collision-free alternative). Without it the
    /// grace only covers the last [`Self::previous_collision_grace`] seconds of the
    /// lookahead, and the robot delays its plan frame after frame to keep the collision
    /// there: it crawls towards a gap it could pass at speed. After the paper's remark that
    /// a collision far ahead is fine (section 2.3). A value at least
    /// `collision_lookahead - previous_collision_grace` turns it off. Default 2.5 (measured:
    /// 1.0 or 2.0 let one of the 1000 random runs commit to a plan grazing an obstacle at
    /// speed, which the next frame's direct trajectory, generated anew, no longer cleared).
    pub committed_collision_time: f64,
    /// Whether [`Self::committed_collision_time`] also covers collisions with obstacles
    /// that move (ours). A collision 2.5 s ahead with a robot at rest stays where it is,
    /// but one with a robot coming the other way closes in at both speeds, and by
    /// the time the grace ends there is no room left to avoid it (crossing teams in
    /// `rows`). `false`: only collisions with obstacles at rest are committed to, and a
    /// collision with a moving obstacle keeps the grace of the last
    /// [`Self::previous_collision_grace`] seconds only. Default false.
    pub committed_moving_obstacles: bool,
    /// Penalty of a present collision, eq. (2) (s). Default 5.0.
    pub collision_penalty: f64,
    /// Factor of the front collision duration, eq. (5). Default 3.0.
    pub front_collision_factor: f64,
    /// Systematic or random intermediate destinations. Default systematic (RoboCup 2018).
    pub sampling: Sampling,
    /// Angle step of the systematic destinations (rad). Default 0.4.
    pub angle_step: f64,
    /// Number of angles (0, ±1, ±2 ... steps). Default 15 (up to ±2.8 rad, below pi).
    pub num_angles: u32,
    /// Distance of the first ring from the robot center (m). Default 0.1.
    pub distance_offset: f64,
    /// Distance between rings (m). Default 1.0.
    pub distance_step: f64,
    /// Number of rings. Default 4 (0.1, 1.1, 2.1, 3.1 m).
    pub num_distances: u32,
    /// Seed of [`Sampling::Random`]. Default 0.
    pub random_seed: u64,
    /// Reset the assumed state from the measurement when the position differs by more than
    /// this (m). Default 0.1.
    pub reset_position_threshold: f64,
    /// ... or the velocity by more than this (m/s). Default 0.3.
    pub reset_velocity_threshold: f64,
    /// Safety (ours, section 2.6 gives no numbers): a collision on the chosen trajectory
    /// sooner than this (s) with a robot or the ball reduces the velocity limit. Default 0.6.
    pub slow_down_time: f64,
    /// ... and with a static obstacle, border or defense area (s). Default 0.3.
    pub slow_down_time_static: f64,
    /// Velocity limit factor while slowing down (of `limits.vmax`). Default 0.5.
    pub slow_down_factor: f64,
    /// A collision sooner than this (s) at a speed above [`Self::emergency_brake_speed`]
    /// triggers the emergency brake (ours). Default 0.2.
    pub emergency_brake_time: f64,
    /// Minimum speed for the emergency brake (m/s, ours). Default 1.0.
    pub emergency_brake_speed: f64,
    /// Destinations inside a defense area or outside the field border obstacle are moved
    /// this far beyond the border of the obstacle (m, ours). Default 0.01.
    pub destination_clearance: f64,
}

impl Default for PlannerParams {
    fn default() -> Self {
        PlannerParams {
            collision_lookahead: 3.0,
            collision_step: 0.1,
            swept_collision_check: true,
            switch_step: 0.2,
            hysteresis_step: 0.0625,
            hysteresis_bonus: 0.15,
            previous_collision_grace: 0.2,
            direct_continuation_grace: true,
            committed_collision_time: 2.5,
            committed_moving_obstacles: false,
            collision_penalty: 5.0,
            front_collision_factor: 3.0,
            sampling: Sampling::Systematic,
            angle_step: 0.4,
            num_angles: 15,
            distance_offset: 0.1,
            distance_step: 1.0,
            num_distances: 4,
            random_seed: 0,
            reset_position_threshold: 0.1,
            reset_velocity_threshold: 0.3,
            slow_down_time: 0.6,
            slow_down_time_static: 0.3,
            slow_down_factor: 0.5,
            emergency_brake_time: 0.2,
            emergency_brake_speed: 1.0,
            destination_clearance: 0.01,
        }
    }
}

impl PlannerParams {
    /// Checks every parameter is finite and in range; the message names the first bad one.
    pub fn validate(&self) -> Result<(), PlanError> {
        let positive = [
            ("collision_lookahead", self.collision_lookahead),
            ("collision_step", self.collision_step),
            ("switch_step", self.switch_step),
            ("hysteresis_step", self.hysteresis_step),
            ("distance_step", self.distance_step),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(PlanError::InvalidParam { name, value });
            }
        }
        if self.previous_collision_grace.is_nan() || self.previous_collision_grace < 0.0 {
            return Err(PlanError::InvalidParam {
                name: "previous_collision_grace",
                value: self.previous_collision_grace,
            });
        }
        let non_negative = [
            ("hysteresis_bonus", self.hysteresis_bonus),
            ("committed_collision_time", self.committed_collision_time),
            ("collision_penalty", self.collision_penalty),
            ("front_collision_factor", self.front_collision_factor),
            ("angle_step", self.angle_step),
            ("distance_offset", self.distance_offset),
            ("reset_position_threshold", self.reset_position_threshold),
            ("reset_velocity_threshold", self.reset_velocity_threshold),
            ("slow_down_time", self.slow_down_time),
            ("slow_down_time_static", self.slow_down_time_static),
            ("slow_down_factor", self.slow_down_factor),
            ("emergency_brake_time", self.emergency_brake_time),
            ("emergency_brake_speed", self.emergency_brake_speed),
            ("destination_clearance", self.destination_clearance),
        ];
        for (name, value) in non_negative {
            if !(value.is_finite() && value >= 0.0) {
                return Err(PlanError::InvalidParam { name, value });
            }
        }
        if self.collision_lookahead / self.collision_step > MAX_STEPS as f64 {
            return Err(PlanError::InvalidParam {
                name: "collision_lookahead / collision_step",
                value: self.collision_lookahead / self.collision_step,
            });
        }
        let r_max =
            self.distance_offset + self.num_distances.saturating_sub(1) as f64 * self.distance_step;
        if r_max.is_nan() || r_max > sslplan_trajectory::MAX_MAGNITUDE {
            return Err(PlanError::InvalidParam {
                name: "distance_offset + (num_distances - 1) * distance_step",
                value: r_max,
            });
        }
        if self.num_angles as usize * self.num_distances as usize > MAX_INTERMEDIATES {
            return Err(PlanError::InvalidParam {
                name: "num_angles * num_distances",
                value: self.num_angles as f64 * self.num_distances as f64,
            });
        }
        Ok(())
    }

    /// Number of intermediate destinations per call (default 60).
    pub fn num_intermediate_destinations(&self) -> usize {
        self.num_angles as usize * self.num_distances as usize
    }
}

/// Most collision steps per candidate (lookahead / step), so buffers are bounded.
pub const MAX_STEPS: usize = 1000;
/// Most intermediate destinations per call.
pub const MAX_INTERMEDIATES: usize = 4096;
/// Most switch times rated along one intermediate destination: later ones are not
/// considered. Only reached with absurd limits or steps (a first trajectory of more than
/// 200 s at the default 0.2 s step, 64 s at the hysteresis step), where it keeps a call
/// bounded instead of looping for ages.
pub const MAX_SWITCH_TIMES: usize = 1024;

/// The default priority of a robot by its id (section 2.6): the id itself, higher is more
/// important. Callers set priorities from roles instead where they have them.
pub fn default_priority(id: RobotId) -> u32 {
    id
}

/// One planning request (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct PlanRequest {
    /// The planning robot's id; the own-robot obstacle with this id is skipped.
    pub id: RobotId,
    /// Its priority (higher is more important): own robots with a lower priority that are
    /// planner-controlled are neglected (priority map, section 2.6). Default
    /// [`default_priority`] of the id.
    pub priority: u32,
    /// Time of this frame (s, monotonic). With it the planner advances along the previous
    /// trajectory to get the assumed state (section 2.6); without it (`None`) the measured
    /// state is used as is.
    pub time: Option<f64>,
    /// Measured position (m).
    pub pos: DVec2,
    /// Measured velocity (m/s).
    pub vel: DVec2,
    /// Destination (m).
    pub dest: DVec2,
    /// Translational limits.
    pub limits: Limits,
    /// Fill the debug record of every candidate ([`Planner::debug_candidates`]).
    pub debug: bool,
}

impl PlanRequest {
    /// A request of robot `id` at `pos` (m) with velocity `vel` (m/s) to `dest` (m), default
    /// priority, no frame time, no debug record.
    pub fn new(id: RobotId, pos: DVec2, vel: DVec2, dest: DVec2, limits: Limits) -> Self {
        PlanRequest {
            id,
            priority: default_priority(id),
            time: None,
            pos,
            vel,
            dest,
            limits,
            debug: false,
        }
    }

    /// With the frame time `time` (s, monotonic).
    pub fn at_time(mut self, time: f64) -> Self {
        self.time = Some(time);
        self
    }

    /// With a priority (higher is more important).
    pub fn with_priority(mut self, priority: u32) -> Self {
        self.priority = priority;
        self
    }

    /// With or without the debug record.
    pub fn with_debug(mut self, debug: bool) -> Self {
        self.debug = debug;
        self
    }
}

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
    /// Eq. (6): the sum.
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

/// The safety verdict on the chosen trajectory (section 2.6).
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
    /// Candidates skipped because their total time alone exceeded the best penalty.
    pub candidates_pruned: u32,
    /// Point-against-obstacle collision checks.
    pub collision_checks: u32,
    /// Time steps stepped over all candidates.
    pub steps: u32,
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
    /// into the field border obstacle.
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

/// Why planning failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// Bad input to the trajectory generator (NaN, infinite, limits <= 0).
    #[error(transparent)]
    Trajectory(#[from] TrajError),
    /// A request value is NaN or infinite.
    #[error("{name} must be a finite number, got {value}")]
    NonFinite {
        /// Which value.
        name: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A planner parameter is out of range.
    #[error("planner parameter {name} is out of range: {value}")]
    InvalidParam {
        /// Which parameter.
        name: &'static str,
        /// The offending value.
        value: f64,
    },
}

/// The per-robot planner: parameters, the state carried from frame to frame and
/// preallocated buffers. `Send`, so planners can run on a thread pool.
#[derive(Debug, Clone)]
pub struct Planner {
    params: PlannerParams,
    state: search::State,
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
            state: search::State::default(),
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

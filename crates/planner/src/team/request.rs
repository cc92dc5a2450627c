//! What a team planner call takes per robot and gives back.

use crate::{PlanError, PlanResult};
use glam::DVec2;
use sslplan_trajectory::{Limits, TrajOrientation};
use sslplan_world::RobotId;

/// Where one robot should go (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct MoveRequest {
    /// The robot's id.
    pub id: RobotId,
    /// Destination (m).
    pub dest: DVec2,
    /// Orientation at the destination (rad); `None` keeps the current one.
    pub orientation: Option<f64>,
    /// Translational limits; `None`: the team model's.
    pub limits: Option<Limits>,
    /// Priority for the priority map (higher is more important); `None`: the id.
    pub priority: Option<u32>,
    /// Fill the planner's debug record of every candidate ([`Planner::debug_candidates`]).
    pub debug: bool,
}

impl MoveRequest {
    /// Robot `id` to `dest` (m) with the model's limits, its current orientation and the
    /// default priority.
    pub fn new(id: RobotId, dest: DVec2) -> Self {
        MoveRequest {
            id,
            dest,
            orientation: None,
            limits: None,
            priority: None,
            debug: false,
        }
    }

    /// With an orientation at the destination (rad).
    pub fn with_orientation(mut self, orientation: f64) -> Self {
        self.orientation = Some(orientation);
        self
    }

    /// With translational limits.
    pub fn with_limits(mut self, limits: Limits) -> Self {
        self.limits = Some(limits);
        self
    }

    /// With a priority (higher is more important).
    pub fn with_priority(mut self, priority: u32) -> Self {
        self.priority = Some(priority);
        self
    }

    /// With or without the planner's debug record.
    pub fn with_debug(mut self, debug: bool) -> Self {
        self.debug = debug;
        self
    }
}

/// Why a robot has no plan this call. Every error means: stop this robot.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TeamPlanError {
    /// The robot is not in the snapshot.
    #[error("robot {id} is not in the world snapshot")]
    NotSeen {
        /// Its id.
        id: RobotId,
    },
    /// The robot was requested twice in one call; the first request counts.
    #[error("robot {id} is requested more than once")]
    DuplicateRequest {
        /// Its id.
        id: RobotId,
    },
    /// The game is halted: every robot stops.
    #[error("the game is halted: every robot stops")]
    Halted,
    /// The snapshot holds a non-finite or absurd value.
    #[error("invalid world snapshot: {0}")]
    InvalidSnapshot(String),
    /// The planner failed (bad request values or parameters).
    #[error(transparent)]
    Plan(#[from] PlanError),
}

/// One robot's outcome of a [`TeamPlanner::plan`] call.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct RobotPlan {
    /// The robot's id.
    pub id: RobotId,
    /// The plan, or why there is none (then the robot must stop).
    pub result: Result<PlanResult, TeamPlanError>,
    /// The orientation trajectory from the seen orientation to the requested one under the
    /// model's rotational limits; `None` without a plan or a requested orientation.
    pub orientation: Option<TrajOrientation>,
    /// The planner asked to slow down, but the slow-down was found less safe than the
    /// plan and waived ([`TeamModel::check_slow_down`]): `result`'s verdict is then free.
    pub slow_down_waived: bool,
    /// Wall-clock time of the planning call (ms, monotonic clock).
    pub clock_ms: f64,
    /// CPU time of the planning thread during the call (ms); 0 without such a clock.
    pub cpu_ms: f64,
}

impl RobotPlan {
    pub(crate) fn failed(id: RobotId, error: TeamPlanError) -> Self {
        RobotPlan {
            id,
            result: Err(error),
            orientation: None,
            slow_down_waived: false,
            clock_ms: 0.0,
            cpu_ms: 0.0,
        }
    }
}

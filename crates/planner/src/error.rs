//! Why a planning call failed ([`PlanError`]).

use sslplan_trajectory::TrajError;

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
    /// More circle obstacles count for the planning robot than the planner steps
    /// ([`crate::MAX_CIRCLE_OBSTACLES`]).
    #[error("{count} circle obstacles count for this robot, at most {max} are supported")]
    TooManyObstacles {
        /// How many circle obstacles counted.
        count: usize,
        /// The limit.
        max: usize,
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

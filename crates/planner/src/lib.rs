//! The trajectory-sampling path planner of the design paper (sections 2.3 to 2.6).
//!
//! API SKETCH (to be completed by the planner issue; keep these names stable):
//! one [`Planner`] per robot holds its state from frame to frame; obstacles are shared
//! read-only so all robots of a team can plan in parallel.

pub mod obstacle;

use glam::DVec2;
pub use obstacle::{Obstacle, ObstacleSet};
use sslplan_trajectory::{Composed2d, Limits, Traj2d, TrajError};

/// Planner parameters; every default is the paper's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlannerParams {
    /// Collision lookahead t_cl (s). Default 3.0.
    pub collision_lookahead: f64,
    /// Collision step (s). Default 0.1.
    pub collision_step: f64,
}

impl Default for PlannerParams {
    fn default() -> Self {
        PlannerParams {
            collision_lookahead: 3.0,
            collision_step: 0.1,
        }
    }
}

/// One planning request (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanRequest {
    /// Measured position (m).
    pub pos: DVec2,
    /// Measured velocity (m/s).
    pub vel: DVec2,
    /// Destination (m).
    pub dest: DVec2,
    /// Translational limits.
    pub limits: Limits,
    /// Fill the debug record of every candidate.
    pub debug: bool,
}

/// What a planning call returns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanResult {
    /// The chosen trajectory.
    pub trajectory: Composed2d,
    /// Number of trajectories generated in this call.
    pub trajectories_generated: u32,
}

/// Why planning failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// Bad input to the trajectory generator.
    #[error(transparent)]
    Trajectory(#[from] TrajError),
}

/// The per-robot planner state.
#[derive(Debug, Clone, Default)]
pub struct Planner {
    params: PlannerParams,
}

impl Planner {
    /// A planner with the given parameters.
    pub fn new(params: PlannerParams) -> Self {
        Planner { params }
    }

    /// The parameters.
    pub fn params(&self) -> &PlannerParams {
        &self.params
    }

    /// Plans one frame. STUB: returns the direct trajectory.
    pub fn plan(
        &mut self,
        req: &PlanRequest,
        _obstacles: &ObstacleSet,
    ) -> Result<PlanResult, PlanError> {
        let t = Traj2d::new(req.pos, req.vel, req.dest, req.limits)?;
        Ok(PlanResult {
            trajectory: Composed2d::single(t),
            trajectories_generated: 1,
        })
    }
}

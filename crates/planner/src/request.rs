//! One planning request ([`PlanRequest`]) and the default priority of the priority map.

use glam::DVec2;
use sslplan_trajectory::Limits;
use sslplan_world::RobotId;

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

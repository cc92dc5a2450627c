//! What a team knows of the world, turned into the planner's obstacles.

use crate::scenario::Side;
use crate::sim::BodyState;
use sslplan_planner::ObstacleSet;
use sslplan_trajectory::Composed2d;
use sslplan_world::{BallTrajectory, Field};

/// A team's view of the world at one tick.
#[derive(Debug, Clone)]
pub struct TeamView<'a> {
    /// The planning team.
    pub side: Side,
    /// The field.
    pub field: &'a Field,
    /// Whether defense areas are obstacles.
    pub defense_areas: bool,
    /// All robots.
    pub bodies: &'a [BodyState],
    /// Planner-controlled robots' executed trajectories: (body index, trajectory, time into it).
    pub executing: Vec<(usize, Composed2d, f64)>,
    /// The ball's trajectory from now on.
    pub ball: Option<BallTrajectory>,
}

/// The obstacles for the robot `body` of the view's team. PLACEHOLDER until the planner's
/// obstacle types land.
pub fn build_obstacles(_view: &TeamView<'_>, _body: usize) -> ObstacleSet {
    ObstacleSet::new()
}

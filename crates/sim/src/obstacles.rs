//! What a team knows of the world at one tick, turned into the planner's obstacles
//! (section 2.5): own robots by their trajectories (planner-controlled ones with their
//! priority), opponents by the motion model, the ball by the two-phase model, the defense
//! areas and the field border.

use crate::scenario::Side;
use crate::sim::BodyState;
use sslplan_planner::{
    default_priority, BallObstacle, DefenseAreaObstacle, FieldBorderObstacle, ObstacleSet,
    OpponentObstacle, OwnRobotObstacle,
};
use sslplan_trajectory::Composed2d;
use sslplan_world::{BallTrajectory, Field, ROBOT_RADIUS};

/// The field border obstacle keeps a robot's center this far inside the field lines (m):
/// the robot's radius, so the whole robot stays on the field (the benchmarks are posed on
/// the field, and the run-off area is not for driving through).
pub const BORDER_MARGIN: f64 = ROBOT_RADIUS;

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
    /// Planner-controlled robots' executed trajectories: (body index, trajectory, time into
    /// it now in s).
    pub executing: Vec<(usize, Composed2d, f64)>,
    /// The ball's trajectory from now on.
    pub ball: Option<BallTrajectory>,
    /// The opponents' motion model.
    pub opponent_model: OpponentModel,
}

/// Overrides of the opponents' motion model (section 2.5); `None` keeps the planner's
/// default ([`OpponentObstacle::new`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OpponentModel {
    /// Acceleration of the motion model (m/s^2).
    pub acc: Option<f64>,
    /// Time after which the predicted circle stops moving and growing (s).
    pub horizon: Option<f64>,
}

impl OpponentModel {
    /// The obstacle of an opponent at `pos` (m) moving with `vel` (m/s).
    pub fn obstacle(&self, pos: glam::DVec2, vel: glam::DVec2) -> OpponentObstacle {
        let mut o = OpponentObstacle::new(pos, vel);
        if let Some(a) = self.acc {
            o.acc = a;
        }
        if let Some(h) = self.horizon {
            o.horizon = h;
        }
        o
    }
}

/// Fills `set` (cleared first) with the obstacles of the view's team. The set is shared by
/// all robots of the team; each planner skips its own robot by id.
pub fn build_obstacles(view: &TeamView<'_>, set: &mut ObstacleSet) {
    set.clear();
    set.push(FieldBorderObstacle::new(
        view.field.boundary(),
        BORDER_MARGIN,
    ));
    if view.defense_areas {
        set.push(DefenseAreaObstacle::new(view.field.own_defense_area()));
        set.push(DefenseAreaObstacle::new(view.field.opponent_defense_area()));
    }
    for (i, b) in view.bodies.iter().enumerate() {
        if b.side == view.side {
            let exec = view.executing.iter().find(|(k, _, _)| *k == i);
            match exec {
                Some((_, traj, t)) => set.push(
                    OwnRobotObstacle::new(b.id, *traj, *t).with_priority(default_priority(b.id)),
                ),
                None if b.vel == glam::DVec2::ZERO => {
                    set.push(OwnRobotObstacle::standing(b.id, b.pos))
                }
                // An own robot that moves without a planner: the opponents' motion model.
                None => set.push(view.opponent_model.obstacle(b.pos, b.vel)),
            }
        } else {
            set.push(view.opponent_model.obstacle(b.pos, b.vel));
        }
    }
    if let Some(ball) = view.ball {
        set.push(BallObstacle::from_trajectory(ball));
    }
}

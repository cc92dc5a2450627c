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
    /// Constant margin around the planner-controlled own robots' trajectories (m); `None`
    /// keeps the planner's default ([`OwnRobotObstacle::DEFAULT_MARGIN_BASE`]).
    pub own_margin: Option<f64>,
    /// Whether planner-controlled own robots carry their priority (section 2.6's priority
    /// map: robots of higher priority neglect them).
    pub priority_map: bool,
}

/// The opponents' motion model (section 2.5) as the simulator's teams use it; `None` keeps
/// the planner's default ([`OpponentObstacle::new`]).
///
/// A moving opponent is predicted further ahead than a static one: the horizon grows with
/// the opponent's speed from `horizon` at rest to `moving_horizon` at [`FULL_HORIZON_SPEED`]
/// and above (continuous, so a robot coming to rest does not make its circle jump). The
/// radius grows by `speed_margin` per m/s of the opponent's speed. A static opponent (all
/// of the `random` and `wall` scenarios) is thus modelled exactly as without them.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OpponentModel {
    /// Acceleration of the motion model (m/s^2).
    pub acc: Option<f64>,
    /// Time after which the predicted circle of a resting opponent stops growing (s).
    pub horizon: Option<f64>,
    /// Time after which the predicted circle of an opponent at [`FULL_HORIZON_SPEED`] or
    /// faster stops moving and growing (s); `None`: the same as `horizon`.
    pub moving_horizon: Option<f64>,
    /// Extra radius per speed of the opponent (m per m/s); `None`: 0.
    pub speed_margin: Option<f64>,
}

/// From this speed (m/s) on an opponent is predicted over the full `moving_horizon`.
pub const FULL_HORIZON_SPEED: f64 = 1.0;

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
        let speed = if vel.is_finite() { vel.length() } else { 0.0 };
        if let Some(hm) = self.moving_horizon.filter(|h| h.is_finite()) {
            let w = (speed / FULL_HORIZON_SPEED).clamp(0.0, 1.0);
            o.horizon += (hm - o.horizon) * w;
        }
        if let Some(m) = self.speed_margin.filter(|m| m.is_finite()) {
            o.radius += m.max(0.0) * speed;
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
                Some((_, traj, t)) => {
                    let mut o = OwnRobotObstacle::new(b.id, *traj, *t);
                    // The priority map (section 2.6): robots of higher priority neglect
                    // this one. Off by default, see `SimConfig::priority_map`.
                    if view.priority_map {
                        o = o.with_priority(default_priority(b.id));
                    }
                    if let Some(m) = view.own_margin {
                        o.margin_base = m;
                    }
                    set.push(o)
                }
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

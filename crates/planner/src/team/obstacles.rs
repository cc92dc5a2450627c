//! The one obstacle builder of the workspace: a world snapshot, the team model and our
//! planner-controlled robots' trajectories in, the obstacle set of one team out
//! (section 2.5).

use super::model::TeamModel;
use super::rules::{rule_zones, Roles};
use crate::obstacle::{
    BallObstacle, BallRestrictionObstacle, DefenseAreaObstacle, FieldBorderObstacle, ObstacleSet,
    OwnRobotObstacle,
};
use sslplan_trajectory::Composed2d;
use sslplan_world::{GameState, RobotId, Team, WorldSnapshot};

/// One of our robots that a planner controls: where it is along which trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlannedRobot {
    /// Its id.
    pub id: RobotId,
    /// The trajectory it drives.
    pub trajectory: Composed2d,
    /// How far along `trajectory` it is at the snapshot's time (s).
    pub time_offset: f64,
    /// Its priority for the priority map (section 2.6).
    pub priority: u32,
}

/// Fills `set` (cleared first, capacity kept) with the obstacles `team` plans against in
/// `snapshot` without named roles (the snapshot's goalkeeper is ours):
/// [`build_obstacles_with_roles`].
pub fn build_obstacles(
    model: &TeamModel,
    team: Team,
    snapshot: &WorldSnapshot,
    planned: &[PlannedRobot],
    set: &mut ObstacleSet,
) {
    let roles = Roles {
        keeper: snapshot.goalkeeper(team),
        ..Roles::default()
    };
    build_obstacles_with_roles(model, team, snapshot, planned, &roles, set);
}

/// Fills `set` (cleared first, capacity kept) with the obstacles `team` plans against in
/// `snapshot`, in this order: the field border, the defense areas (ours allowed to our
/// goalkeeper), the game state's zones ([`rule_zones`], exempting the robots `roles` names
/// where the state allows them), every robot in snapshot order, the ball. Our robots in `planned` are obstacles along their trajectories (with
/// their priority when the model's priority map is on); our other robots stand when at
/// rest and follow the opponents' motion model when they move; opponents follow it always.
/// During STOP the ball is a restricted circle of `stop_ball_radius`, otherwise it moves on
/// the ball model. Each robot's planner skips its own obstacle by id.
pub fn build_obstacles_with_roles(
    model: &TeamModel,
    team: Team,
    snapshot: &WorldSnapshot,
    planned: &[PlannedRobot],
    roles: &Roles,
    set: &mut ObstacleSet,
) {
    set.clear();
    let field = &snapshot.field;
    set.push(FieldBorderObstacle::new(
        field.playing_area(),
        model.border_margin,
    ));
    if model.defense_areas {
        let ours = snapshot.own_goal_sign(team);
        for (area, sign) in [
            (field.own_defense_area(), -1.0),
            (field.opponent_defense_area(), 1.0),
        ] {
            let keeper = roles.keeper.filter(|_| sign == ours);
            set.push(
                DefenseAreaObstacle::with_margin(area, model.defense_area_margin)
                    .with_keeper(keeper),
            );
        }
    }
    for zone in rule_zones(model, team, snapshot, roles)
        .into_iter()
        .flatten()
    {
        set.push(zone);
    }
    for r in &snapshot.robots {
        if r.team != team {
            set.push(model.opponent.obstacle(r.pos, r.vel));
            continue;
        }
        match planned.iter().find(|p| p.id == r.id) {
            Some(p) => set.push(planned_obstacle(model, p)),
            None if r.vel == glam::DVec2::ZERO => {
                let mut o = OwnRobotObstacle::standing(r.id, r.pos);
                o.margin_base = model.own_standing_margin;
                o.margin_per_speed = model.own_margin_per_speed;
                set.push(o);
            }
            // One of ours that moves without a plan (yet): the opponents' motion model,
            // skipped by its own planner.
            None => {
                let mut o = model.opponent.obstacle(r.pos, r.vel);
                o.own_id = Some(r.id);
                set.push(o);
            }
        }
    }
    if let Some(b) = snapshot.ball {
        if snapshot.game == GameState::Stop {
            set.push(BallRestrictionObstacle::new(b.pos, model.stop_ball_radius));
        } else {
            let mut o = BallObstacle::new(&model.ball, b.pos, b.vel);
            o.radius = model.ball_radius;
            set.push(o);
        }
    }
}

/// The obstacle of our planner-controlled robot `p`: along its trajectory with the planned
/// margins and, with the priority map on, its priority while it is on its way. Section
/// 2.6's priority map neglects robots on their way only: one that has arrived (its
/// trajectory ended) is not neglected, as nobody can expect it to leave its destination
/// for a robot passing by.
pub(crate) fn planned_obstacle(model: &TeamModel, p: &PlannedRobot) -> OwnRobotObstacle {
    let mut o = OwnRobotObstacle::new(p.id, p.trajectory, p.time_offset);
    o.margin_base = model.own_planned_margin;
    o.margin_per_speed = model.own_margin_per_speed;
    if model.priority_map && p.time_offset < p.trajectory.total_time() {
        o = o.with_priority(p.priority);
    }
    o
}

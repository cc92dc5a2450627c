//! The obstacles robot 0 plans against in the benchmark constellations of
//! [`sslplan_world::constellation`] (design paper, section 2.7): the field border, our
//! defense area, our other robots standing (never neglected), the opponents standing, and
//! the ball at rest. Used by the criterion benchmark, the tests and the replay example.

use crate::obstacle::{
    BallObstacle, DefenseAreaObstacle, FieldBorderObstacle, ObstacleSet, OpponentObstacle,
    OwnRobotObstacle,
};
use sslplan_world::constellation::{Constellation, Side};
use sslplan_world::{BallModel, DVec2, ROBOT_RADIUS};

/// Fills `set` (cleared first, capacity kept) with the obstacles of `c` for robot 0: the
/// field border (the robot's body stays on the field, margin [`ROBOT_RADIUS`]), the defense
/// area if any ([`DefenseAreaObstacle::new`]), every other robot standing with the default
/// margins, and the ball at rest.
pub fn constellation_obstacles(c: &Constellation, set: &mut ObstacleSet) {
    set.clear();
    set.push(FieldBorderObstacle::new(
        c.field.playing_area(),
        ROBOT_RADIUS,
    ));
    if let Some(d) = c.defense_area {
        set.push(DefenseAreaObstacle::new(d));
    }
    for r in c.robots.iter().skip(1) {
        match r.side {
            Side::Own => set.push(OwnRobotObstacle::standing(r.id, r.pos)),
            Side::Opponent => set.push(OpponentObstacle::new(r.pos, DVec2::ZERO)),
        }
    }
    set.push(BallObstacle::new(
        &BallModel::default(),
        c.ball,
        DVec2::ZERO,
    ));
}

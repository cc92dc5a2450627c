//! Time-dependent obstacles (design paper, section 2.5).
//!
//! Every obstacle answers where it is at a time `t` (s from the planning call) as a
//! [`Shape`]; [`Obstacle::colliding`] and [`Obstacle::distance`] follow from it. The planner
//! treats the planning robot as a point, so every obstacle already includes the planning
//! robot's radius ([`ROBOT_RADIUS`](sslplan_world::ROBOT_RADIUS)) in its size: a robot-robot obstacle has radius
//! `2 * ROBOT_RADIUS = 0.18 m` plus a margin.
//!
//! Built-in obstacles:
//! * static: [`CircleObstacle`], [`RectObstacle`], [`DefenseAreaObstacle`] (rectangle plus a
//!   margin), [`FieldBorderObstacle`] (everything outside the field minus a margin),
//!   [`BallRestrictionObstacle`] (the circle around the ball, for example 0.5 m in STOP);
//! * [`OwnRobotObstacle`]: one of our robots along its planned [`Composed2d`](sslplan_trajectory::Composed2d), with a margin
//!   growing with its speed, and its place in the priority map (section 2.6);
//! * [`OpponentObstacle`]: a circle moved along the opponent's velocity whose radius grows
//!   with a fixed-acceleration motion model, up to a horizon;
//! * [`BallObstacle`]: the ball along the two-phase [`BallModel`](sslplan_world::BallModel) trajectory.
//!
//! An [`ObstacleSet`] holds the obstacles of one frame; it is `Sync`, built once per frame
//! and shared read-only by the planners of all robots of a team. [`ObstacleSet::clear`] keeps
//! its capacity, so rebuilding it every frame with built-in obstacles allocates nothing.
//!
//! Files: [`Shape`] in `shape.rs`, the static obstacles in `fixed.rs`, the moving ones in
//! `moving.rs`, [`ObstacleSet`] in `set.rs`.

mod fixed;
mod moving;
mod set;
mod shape;

pub use fixed::{
    BallRestrictionObstacle, CircleObstacle, DefenseAreaObstacle, FieldBorderObstacle, RectObstacle,
};
pub use moving::{BallObstacle, OpponentObstacle, OwnRobotObstacle};
pub use set::{ObstacleEntry, ObstacleSet};
pub use shape::Shape;

use glam::DVec2;
use sslplan_world::RobotId;

/// What kind of thing an obstacle is; the safety verdict (section 2.6) depends on it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ObstacleKind {
    /// A static shape (circle, rectangle).
    Static,
    /// A defense area.
    DefenseArea,
    /// The field border.
    FieldBorder,
    /// The restricted circle around the ball.
    BallRestriction,
    /// One of our robots.
    OwnRobot,
    /// An opponent robot.
    Opponent,
    /// The ball.
    Ball,
    /// A user-defined obstacle.
    Custom,
}

impl ObstacleKind {
    /// Whether the obstacle is a robot (own or opponent): collisions with these are contacts.
    pub fn is_robot(self) -> bool {
        matches!(self, ObstacleKind::OwnRobot | ObstacleKind::Opponent)
    }
}

/// The robot an obstacle stands for, for the priority map (section 2.6).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RobotTag {
    /// The robot's id.
    pub id: RobotId,
    /// Its priority when it is planner-controlled (higher is more important); `None` when
    /// it does not plan around others (standing, or driven by something else), so that no
    /// robot ever neglects it.
    pub priority: Option<u32>,
}

/// Anything the planner must not collide with, possibly moving over time (section 2.5).
///
/// Implement [`Obstacle::shape_at`] and [`Obstacle::kind`]; the rest has defaults.
pub trait Obstacle: Send + Sync + std::fmt::Debug {
    /// Where the obstacle is at time `t` (s from the planning call, >= 0).
    fn shape_at(&self, t: f64) -> Shape;

    /// What the obstacle is.
    fn kind(&self) -> ObstacleKind;

    /// Whether `point` (m) collides with the obstacle at time `t` (s from now).
    #[inline]
    fn colliding(&self, point: DVec2, t: f64) -> bool {
        self.shape_at(t).contains(point)
    }

    /// Signed distance (m) from `point` to the obstacle at time `t` (s): negative inside.
    #[inline]
    fn distance(&self, point: DVec2, t: f64) -> f64 {
        self.shape_at(t).signed_distance(point)
    }

    /// The robot this obstacle stands for, if it is one of ours (priority map).
    fn robot_tag(&self) -> Option<RobotTag> {
        None
    }

    /// Wraps the obstacle for an [`ObstacleSet`]. Built-in obstacles are stored inline
    /// (no allocation); others are boxed.
    fn into_entry(self) -> ObstacleEntry
    where
        Self: Sized + 'static,
    {
        ObstacleEntry::Custom(Box::new(self))
    }
}

/// `v` when finite, else `d` (obstacles built from bad numbers stay finite).
pub(crate) fn finite_or(v: f64, d: f64) -> f64 {
    if v.is_finite() {
        v
    } else {
        d
    }
}

//! Obstacles that never move: circles, rectangles, defense areas, the field border and the
//! restricted circle around the ball.

use super::{finite_or, Obstacle, ObstacleEntry, ObstacleKind, Shape};
use glam::DVec2;
use sslplan_world::{Rect, ROBOT_RADIUS};

/// A static circle (m). Collides strictly inside.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CircleObstacle {
    /// Center (m).
    pub center: DVec2,
    /// Radius (m), already including the planning robot's radius.
    pub radius: f64,
}

impl CircleObstacle {
    /// A circle of `radius` (m) around `center` (m).
    pub fn new(center: DVec2, radius: f64) -> Self {
        CircleObstacle { center, radius }
    }
}

/// A static axis-aligned rectangle (m), collides inside.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RectObstacle {
    /// The rectangle (m), already grown by the planning robot's radius where wanted.
    pub rect: Rect,
}

impl RectObstacle {
    /// A rectangle obstacle.
    pub fn new(rect: Rect) -> Self {
        RectObstacle { rect }
    }
}

/// A defense area with a margin (m): collides inside the area or closer than `margin` to it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefenseAreaObstacle {
    /// The defense area (for example [`sslplan_world::Field::own_defense_area`]).
    pub area: Rect,
    /// Margin (m). [`DefenseAreaObstacle::new`] uses the robot radius plus 0.05 m, so the
    /// robot's body stays 5 cm outside.
    pub margin: f64,
}

impl DefenseAreaObstacle {
    /// Default margin: robot radius plus 0.05 m (m).
    pub const DEFAULT_MARGIN: f64 = ROBOT_RADIUS + 0.05;

    /// The defense area `area` with [`Self::DEFAULT_MARGIN`].
    pub fn new(area: Rect) -> Self {
        DefenseAreaObstacle {
            area,
            margin: Self::DEFAULT_MARGIN,
        }
    }

    /// The defense area `area` with an explicit margin (m).
    pub fn with_margin(area: Rect, margin: f64) -> Self {
        DefenseAreaObstacle { area, margin }
    }
}

/// The field border: collides outside `area` shrunk by `margin` (m). A negative margin lets
/// the robot use part of the run-off area.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldBorderObstacle {
    /// The allowed area (for example [`sslplan_world::Field::playing_area`] or
    /// [`sslplan_world::Field::boundary`]).
    pub area: Rect,
    /// Margin inwards (m).
    pub margin: f64,
}

impl FieldBorderObstacle {
    /// Collides outside `area` shrunk by `margin` (m).
    pub fn new(area: Rect, margin: f64) -> Self {
        FieldBorderObstacle { area, margin }
    }
}

/// The restricted circle around the ball (for example 0.5 m in STOP), static.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallRestrictionObstacle {
    /// Ball position (m).
    pub center: DVec2,
    /// Restricted radius (m), measured to the robot's center.
    pub radius: f64,
}

impl BallRestrictionObstacle {
    /// The rule's 0.5 m distance to the ball during STOP plus the robot radius (m).
    pub const STOP_RADIUS: f64 = sslplan_world::rules::STOP_BALL_DISTANCE + ROBOT_RADIUS;

    /// A restricted circle of `radius` (m, to the robot's center) around the ball at
    /// `center` (m).
    pub fn new(center: DVec2, radius: f64) -> Self {
        BallRestrictionObstacle { center, radius }
    }
}

impl Obstacle for CircleObstacle {
    #[inline]
    fn shape_at(&self, _t: f64) -> Shape {
        Shape::Circle {
            center: self.center,
            radius: finite_or(self.radius, 0.0).max(0.0),
        }
    }
    fn kind(&self) -> ObstacleKind {
        ObstacleKind::Static
    }
    fn into_entry(self) -> ObstacleEntry {
        ObstacleEntry::Circle(self)
    }
}

impl Obstacle for RectObstacle {
    #[inline]
    fn shape_at(&self, _t: f64) -> Shape {
        Shape::Rect {
            rect: self.rect,
            margin: 0.0,
        }
    }
    fn kind(&self) -> ObstacleKind {
        ObstacleKind::Static
    }
    fn into_entry(self) -> ObstacleEntry {
        ObstacleEntry::Rect(self)
    }
}

impl Obstacle for DefenseAreaObstacle {
    #[inline]
    fn shape_at(&self, _t: f64) -> Shape {
        Shape::Rect {
            rect: self.area,
            margin: finite_or(self.margin, 0.0).max(0.0),
        }
    }
    fn kind(&self) -> ObstacleKind {
        ObstacleKind::DefenseArea
    }
    fn into_entry(self) -> ObstacleEntry {
        ObstacleEntry::DefenseArea(self)
    }
}

impl Obstacle for FieldBorderObstacle {
    #[inline]
    fn shape_at(&self, _t: f64) -> Shape {
        Shape::Outside {
            rect: self.area.grown(-finite_or(self.margin, 0.0)),
        }
    }
    fn kind(&self) -> ObstacleKind {
        ObstacleKind::FieldBorder
    }
    fn into_entry(self) -> ObstacleEntry {
        ObstacleEntry::FieldBorder(self)
    }
}

impl Obstacle for BallRestrictionObstacle {
    #[inline]
    fn shape_at(&self, _t: f64) -> Shape {
        Shape::Circle {
            center: self.center,
            radius: finite_or(self.radius, 0.0).max(0.0),
        }
    }
    fn kind(&self) -> ObstacleKind {
        ObstacleKind::BallRestriction
    }
    fn into_entry(self) -> ObstacleEntry {
        ObstacleEntry::BallRestriction(self)
    }
}

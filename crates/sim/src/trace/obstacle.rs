//! Obstacles in traces and in the field view's frames: what the team model's obstacle set
//! (`sslplan_planner::team::build_obstacles`) looks like at one instant, as plain shapes
//! rounded to 1 mm.

use serde::{Deserialize, Serialize};
use sslplan_planner::{ObstacleKind, ObstacleSet, Shape};

/// What an obstacle stands for (colours on the page).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TraceObstacleKind {
    /// The field border (everything outside the allowed area).
    Border,
    /// A defense area with its margin.
    DefenseArea,
    /// A zone of the game state, or the restricted circle around the ball.
    Zone,
    /// One of our robots.
    Own,
    /// An opponent robot.
    Opponent,
    /// The ball.
    Ball,
    /// Any other shape.
    Other,
}

impl From<ObstacleKind> for TraceObstacleKind {
    fn from(k: ObstacleKind) -> Self {
        match k {
            ObstacleKind::FieldBorder => TraceObstacleKind::Border,
            ObstacleKind::DefenseArea => TraceObstacleKind::DefenseArea,
            ObstacleKind::RuleZone | ObstacleKind::BallRestriction => TraceObstacleKind::Zone,
            ObstacleKind::OwnRobot => TraceObstacleKind::Own,
            ObstacleKind::Opponent => TraceObstacleKind::Opponent,
            ObstacleKind::Ball => TraceObstacleKind::Ball,
            ObstacleKind::Static | ObstacleKind::Custom => TraceObstacleKind::Other,
        }
    }
}

/// A region a robot's center must not enter, at one instant (m). JSON: `{"circle":[x, y,
/// r]}`, `{"rect":[x0, y0, x1, y1, margin]}`, `{"capsule":[ax, ay, bx, by, r]}`,
/// `{"outside":[x0, y0, x1, y1]}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TraceShape {
    /// Inside the circle: center and radius.
    Circle([f64; 3]),
    /// Closer than the margin to the rectangle (lower-left, upper-right corner, margin).
    Rect([f64; 5]),
    /// Closer than the radius to the segment (both ends, radius).
    Capsule([f64; 5]),
    /// Outside the rectangle (lower-left, upper-right corner).
    Outside([f64; 4]),
}

/// One obstacle at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TraceObstacle {
    /// What it is.
    pub kind: TraceObstacleKind,
    /// Where it is.
    pub shape: TraceShape,
}

/// Rounds to 1 mm; a non-finite value becomes 0 (JSON has no NaN).
fn mm(v: f64) -> f64 {
    let r = (v * 1000.0).round() / 1000.0;
    if r.is_finite() {
        r
    } else {
        0.0
    }
}

impl TraceShape {
    /// `shape` rounded to 1 mm; `None` for an empty shape.
    pub fn of(shape: &Shape) -> Option<TraceShape> {
        Some(match *shape {
            Shape::Empty => return None,
            Shape::Circle { center, radius } => {
                TraceShape::Circle([center.x, center.y, radius].map(mm))
            }
            Shape::Rect { rect, margin } => {
                TraceShape::Rect([rect.min.x, rect.min.y, rect.max.x, rect.max.y, margin].map(mm))
            }
            Shape::Capsule { a, b, radius } => {
                TraceShape::Capsule([a.x, a.y, b.x, b.y, radius].map(mm))
            }
            Shape::Outside { rect } => {
                TraceShape::Outside([rect.min.x, rect.min.y, rect.max.x, rect.max.y].map(mm))
            }
        })
    }

    /// Every number of the shape.
    pub fn numbers(&self) -> &[f64] {
        match self {
            TraceShape::Circle(v) => v,
            TraceShape::Rect(v) | TraceShape::Capsule(v) => v,
            TraceShape::Outside(v) => v,
        }
    }
}

impl TraceObstacle {
    /// An obstacle of `kind` at the instant it has `shape`; `None` for an empty shape.
    pub fn of(kind: ObstacleKind, shape: &Shape) -> Option<TraceObstacle> {
        Some(TraceObstacle {
            kind: kind.into(),
            shape: TraceShape::of(shape)?,
        })
    }
}

/// Writes the obstacles of `set` at time `t` (s from the set's planning call) into `out`
/// (cleared first, capacity kept): allocates nothing once `out` has grown.
pub fn obstacles_at(set: &ObstacleSet, t: f64, out: &mut Vec<TraceObstacle>) {
    out.clear();
    out.extend(
        set.entries()
            .iter()
            .filter_map(|e| TraceObstacle::of(e.as_obstacle().kind(), &e.shape_at(t))),
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;
    use sslplan_planner::{CircleObstacle, FieldBorderObstacle, OpponentObstacle};
    use sslplan_world::Field;

    #[test]
    fn shapes_read_as_the_page_reads_them() {
        let field = Field::DIVISION_B;
        let mut set = ObstacleSet::new();
        set.push(FieldBorderObstacle::new(field.playing_area(), 0.1));
        set.push(CircleObstacle::new(DVec2::new(1.00049, -2.0), 0.25));
        let mut o = OpponentObstacle::new(DVec2::new(0.5, 0.5), DVec2::ZERO);
        o.radius = 0.2;
        set.push(o);
        let mut out = Vec::new();
        obstacles_at(&set, 0.0, &mut out);
        assert_eq!(out.len(), 3);
        let v: serde_json::Value = serde_json::to_value(&out).unwrap();
        assert_eq!(v[0]["kind"], "border");
        // The border's allowed area is the playing area shrunk by the margin.
        assert_eq!(v[0]["shape"]["outside"][0], -4.4);
        assert_eq!(v[1]["kind"], "other");
        assert_eq!(
            v[1]["shape"]["circle"],
            serde_json::json!([1.0, -2.0, 0.25])
        );
        assert_eq!(v[2]["kind"], "opponent");
        assert_eq!(v[2]["shape"]["circle"][2], 0.2);
        let back: Vec<TraceObstacle> = serde_json::from_value(v).unwrap();
        assert_eq!(back, out);
    }

    #[test]
    fn empty_and_non_finite_shapes() {
        assert_eq!(TraceShape::of(&Shape::Empty), None);
        let s = TraceShape::of(&Shape::Circle {
            center: DVec2::new(f64::NAN, 1.0),
            radius: f64::INFINITY,
        })
        .unwrap();
        assert_eq!(s, TraceShape::Circle([0.0, 1.0, 0.0]));
    }
}

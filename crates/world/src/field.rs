//! Field geometry (SSL rules: Division A 12 x 9 m, Division B 9 x 6 m).

use glam::DVec2;
use serde::{Deserialize, Serialize};

/// The two SSL divisions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Division {
    /// Division A: 12 x 9 m field.
    DivisionA,
    /// Division B: 9 x 6 m field.
    DivisionB,
}

/// An axis-aligned rectangle (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Rect {
    /// Lower-left corner (m).
    pub min: DVec2,
    /// Upper-right corner (m).
    pub max: DVec2,
}

impl Rect {
    /// The rectangle spanned by two corners in any order.
    pub fn from_corners(a: DVec2, b: DVec2) -> Self {
        Rect {
            min: a.min(b),
            max: a.max(b),
        }
    }

    /// This rectangle grown by `margin` on every side (m; negative shrinks).
    pub fn grown(&self, margin: f64) -> Self {
        Rect {
            min: self.min - DVec2::splat(margin),
            max: self.max + DVec2::splat(margin),
        }
    }

    /// Whether `p` lies inside or on the border.
    #[inline]
    pub fn contains(&self, p: DVec2) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }

    /// Signed distance from `p` to the rectangle (m): negative inside.
    #[inline]
    pub fn signed_distance(&self, p: DVec2) -> f64 {
        let c = 0.5 * (self.min + self.max);
        let h = 0.5 * (self.max - self.min);
        let q = (p - c).abs() - h;
        q.max(DVec2::ZERO).length() + q.x.max(q.y).min(0.0)
    }

    /// The closest point of the rectangle to `p` (`p` itself when inside).
    #[inline]
    pub fn clamp(&self, p: DVec2) -> DVec2 {
        p.clamp(self.min, self.max)
    }

    /// Center (m).
    pub fn center(&self) -> DVec2 {
        0.5 * (self.min + self.max)
    }

    /// Size (m).
    pub fn size(&self) -> DVec2 {
        self.max - self.min
    }
}

/// Field geometry (m). The playing area is `[-length/2, length/2] x [-width/2, width/2]`;
/// our goal is at negative x, the opponent goal at positive x.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Field {
    /// Length of the playing area along x (m).
    pub length: f64,
    /// Width of the playing area along y (m).
    pub width: f64,
    /// Depth of a defense area along x (m).
    pub defense_area_depth: f64,
    /// Width of a defense area along y (m).
    pub defense_area_width: f64,
    /// Width of a goal between the inner sides of the posts (m).
    pub goal_width: f64,
    /// Depth of a goal (m).
    pub goal_depth: f64,
    /// Width of the run-off area between field lines and boundary walls (m).
    pub boundary_width: f64,
    /// Radius of the center circle (m).
    pub center_circle_radius: f64,
}

impl Field {
    /// Division A: 12 x 9 m, defense area 1.8 x 3.6 m, goal 1.8 m wide (SSL rules 2024+).
    pub const DIVISION_A: Field = Field {
        length: 12.0,
        width: 9.0,
        defense_area_depth: 1.8,
        defense_area_width: 3.6,
        goal_width: 1.8,
        goal_depth: 0.18,
        boundary_width: 0.3,
        center_circle_radius: 0.5,
    };

    /// Division B: 9 x 6 m, defense area 1.0 x 2.0 m, goal 1.0 m wide (SSL rules 2024+).
    pub const DIVISION_B: Field = Field {
        length: 9.0,
        width: 6.0,
        defense_area_depth: 1.0,
        defense_area_width: 2.0,
        goal_width: 1.0,
        goal_depth: 0.18,
        boundary_width: 0.3,
        center_circle_radius: 0.5,
    };

    /// The field of a division.
    pub fn of(division: Division) -> Field {
        match division {
            Division::DivisionA => Self::DIVISION_A,
            Division::DivisionB => Self::DIVISION_B,
        }
    }

    /// The playing area inside the field lines.
    pub fn playing_area(&self) -> Rect {
        let h = DVec2::new(self.length / 2.0, self.width / 2.0);
        Rect { min: -h, max: h }
    }

    /// The area inside the boundary walls (playing area plus run-off).
    pub fn boundary(&self) -> Rect {
        self.playing_area().grown(self.boundary_width)
    }

    /// Our defense area (at negative x), extended behind the goal line to the boundary.
    pub fn own_defense_area(&self) -> Rect {
        let x0 = -self.length / 2.0;
        Rect {
            min: DVec2::new(x0 - self.boundary_width, -self.defense_area_width / 2.0),
            max: DVec2::new(x0 + self.defense_area_depth, self.defense_area_width / 2.0),
        }
    }

    /// The opponent defense area (at positive x), extended behind the goal line.
    pub fn opponent_defense_area(&self) -> Rect {
        let own = self.own_defense_area();
        Rect::from_corners(-own.min, -own.max)
    }

    /// Center of the opponent goal line (m).
    pub fn opponent_goal_center(&self) -> DVec2 {
        DVec2::new(self.length / 2.0, 0.0)
    }

    /// Center of our goal line (m).
    pub fn own_goal_center(&self) -> DVec2 {
        DVec2::new(-self.length / 2.0, 0.0)
    }

    /// The opponent goal posts (inner edges) at positive x: (lower y, upper y).
    pub fn opponent_goal_posts(&self) -> (DVec2, DVec2) {
        let x = self.length / 2.0;
        (
            DVec2::new(x, -self.goal_width / 2.0),
            DVec2::new(x, self.goal_width / 2.0),
        )
    }

    /// Checks the geometry is finite and positive; returns a message for the first problem.
    pub fn validate(&self) -> Result<(), String> {
        let vals = [
            ("length", self.length),
            ("width", self.width),
            ("defense_area_depth", self.defense_area_depth),
            ("defense_area_width", self.defense_area_width),
            ("goal_width", self.goal_width),
        ];
        for (name, v) in vals {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!(
                    "field {name} must be finite and > 0, got {}",
                    sslplan_trajectory::Compact(v)
                ));
            }
        }
        if self.defense_area_depth >= self.length / 2.0 || self.defense_area_width > self.width {
            return Err("defense area does not fit in the field half".into());
        }
        if !(self.boundary_width.is_finite() && self.boundary_width >= 0.0) {
            return Err(format!(
                "boundary_width must be >= 0, got {}",
                sslplan_trajectory::Compact(self.boundary_width)
            ));
        }
        Ok(())
    }
}

impl Default for Field {
    fn default() -> Self {
        Self::DIVISION_A
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rect_signed_distance_matches_hand_values() {
        let r = Rect::from_corners(DVec2::new(0.0, 0.0), DVec2::new(2.0, 1.0));
        assert!((r.signed_distance(DVec2::new(3.0, 0.5)) - 1.0).abs() < 1e-12);
        assert!((r.signed_distance(DVec2::new(1.0, 0.5)) + 0.5).abs() < 1e-12);
        assert!((r.signed_distance(DVec2::new(5.0, 5.0)) - 5.0).abs() < 1e-12);
    }

    #[test]
    fn defense_areas_mirror() {
        let f = Field::DIVISION_A;
        let own = f.own_defense_area();
        let opp = f.opponent_defense_area();
        assert!(own.contains(DVec2::new(-5.5, 1.7)));
        assert!(!own.contains(DVec2::new(-4.1, 0.0)));
        assert!(opp.contains(DVec2::new(5.5, -1.7)));
        assert_eq!(f.validate(), Ok(()));
    }
}

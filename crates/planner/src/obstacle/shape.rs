//! Where an obstacle is at one instant ([`Shape`]): containment, signed distance, bounding
//! box and the nearest point outside.

use glam::DVec2;
use sslplan_world::Rect;

/// Where an obstacle is at one instant: the region a point must not enter (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// Collides nowhere.
    Empty,
    /// Collides strictly inside the circle.
    Circle {
        /// Center (m).
        center: DVec2,
        /// Radius (m), >= 0.
        radius: f64,
    },
    /// Collides strictly closer than `margin` to the rectangle or inside it (a rectangle with
    /// rounded corners of radius `margin`).
    Rect {
        /// The rectangle (m).
        rect: Rect,
        /// Margin around it (m), >= 0.
        margin: f64,
    },
    /// Collides strictly outside the rectangle (the field border).
    Outside {
        /// The allowed area (m).
        rect: Rect,
    },
}

impl Shape {
    /// Whether `p` (m) collides.
    #[inline]
    pub fn contains(&self, p: DVec2) -> bool {
        match *self {
            Shape::Empty => false,
            Shape::Circle { center, radius } => (p - center).length_squared() < radius * radius,
            Shape::Rect { rect, margin } => {
                // Squared distance from outside to the rectangle, no sqrt.
                let q = (rect.min - p).max(DVec2::ZERO) + (p - rect.max).max(DVec2::ZERO);
                rect.contains(p) || q.length_squared() < margin * margin
            }
            Shape::Outside { rect } => !rect.contains(p),
        }
    }

    /// Signed distance from `p` (m) to the colliding region: negative inside it, positive
    /// outside; `f64::INFINITY` for [`Shape::Empty`].
    #[inline]
    pub fn signed_distance(&self, p: DVec2) -> f64 {
        match *self {
            Shape::Empty => f64::INFINITY,
            Shape::Circle { center, radius } => (p - center).length() - radius,
            Shape::Rect { rect, margin } => rect.signed_distance(p) - margin,
            Shape::Outside { rect } => -rect.signed_distance(p),
        }
    }

    /// An axis-aligned box containing the colliding region, `None` when unbounded (the field
    /// border) or empty.
    #[inline]
    pub fn bounding_box(&self) -> Option<Rect> {
        match *self {
            Shape::Empty | Shape::Outside { .. } => None,
            Shape::Circle { center, radius } => Some(Rect {
                min: center - DVec2::splat(radius),
                max: center + DVec2::splat(radius),
            }),
            Shape::Rect { rect, margin } => Some(rect.grown(margin)),
        }
    }

    /// The closest point to `p` that does not collide (pushed `clearance` m beyond the
    /// border); `p` itself when it does not collide.
    pub fn project_out(&self, p: DVec2, clearance: f64) -> DVec2 {
        if !self.contains(p) {
            return p;
        }
        match *self {
            Shape::Empty => p,
            Shape::Circle { center, radius } => {
                let d = p - center;
                let len = d.length();
                let dir = if len > 1e-12 { d / len } else { DVec2::X };
                center + dir * (radius + clearance)
            }
            Shape::Rect { rect, margin } => {
                let r = rect.grown(margin + clearance);
                // Leave through the nearest side.
                let cands = [
                    (p.x - r.min.x, DVec2::new(r.min.x, p.y)),
                    (r.max.x - p.x, DVec2::new(r.max.x, p.y)),
                    (p.y - r.min.y, DVec2::new(p.x, r.min.y)),
                    (r.max.y - p.y, DVec2::new(p.x, r.max.y)),
                ];
                let mut best = cands[0];
                for c in &cands[1..] {
                    if c.0 < best.0 {
                        best = *c;
                    }
                }
                best.1
            }
            Shape::Outside { rect } => {
                let c = clearance.clamp(0.0, 0.5 * rect.size().min_element().max(0.0));
                rect.grown(-c).clamp(p)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn rect() -> Rect {
        Rect::from_corners(DVec2::new(-1.0, -0.5), DVec2::new(2.0, 1.5))
    }

    proptest! {
        #[test]
        fn contains_agrees_with_an_independent_distance(x in -4.0..4.0f64, y in -4.0..4.0f64,
                                                        m in 0.0..1.0f64) {
            let p = DVec2::new(x, y);
            // Independent: distance to the rectangle by clamping.
            let r = rect();
            let q = DVec2::new(x.clamp(-1.0, 2.0), y.clamp(-0.5, 1.5));
            let dist = (p - q).length();
            let inside = (-1.0..=2.0).contains(&x) && (-0.5..=1.5).contains(&y);
            let s = Shape::Rect { rect: r, margin: m };
            prop_assert_eq!(s.contains(p), inside || dist < m);
            let o = Shape::Outside { rect: r };
            prop_assert_eq!(o.contains(p), !inside);
            let c = Shape::Circle { center: DVec2::new(0.5, 0.2), radius: m };
            prop_assert_eq!(c.contains(p), (p - DVec2::new(0.5, 0.2)).length() < m);
            // The signed distance is negative exactly where it collides (off the border).
            for shape in [s, o, c] {
                let sd = shape.signed_distance(p);
                if sd.abs() > 1e-9 {
                    prop_assert_eq!(shape.contains(p), sd < 0.0);
                }
            }
            // Projecting out leaves a non-colliding point.
            for shape in [s, c] {
                prop_assert!(!shape.contains(shape.project_out(p, 1e-6)));
            }
        }
    }
}

//! Time-dependent obstacles (design paper, section 2.5). API SKETCH.

use glam::DVec2;

/// Anything the planner must not collide with, possibly moving over time.
pub trait Obstacle: Send + Sync + std::fmt::Debug {
    /// Whether `point` (m) collides with the obstacle at time `t` (s from now).
    fn colliding(&self, point: DVec2, t: f64) -> bool;
}

/// A set of obstacles shared read-only by the planners of one team.
#[derive(Debug, Default)]
pub struct ObstacleSet {
    items: Vec<Box<dyn Obstacle>>,
}

impl ObstacleSet {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds an obstacle.
    pub fn push(&mut self, o: impl Obstacle + 'static) {
        self.items.push(Box::new(o));
    }

    /// The obstacles.
    pub fn iter(&self) -> impl Iterator<Item = &dyn Obstacle> {
        self.items.iter().map(|b| b.as_ref())
    }
}

//! The obstacles of one frame ([`ObstacleSet`]), stored inline for the built-in kinds.

use super::{
    BallObstacle, BallRestrictionObstacle, CircleObstacle, DefenseAreaObstacle,
    FieldBorderObstacle, Obstacle, OpponentObstacle, OwnRobotObstacle, RectObstacle,
    RuleZoneObstacle, Shape,
};
use glam::DVec2;

/// One obstacle stored in an [`ObstacleSet`]: the built-in ones inline, others boxed.
// Stored inline on purpose: rebuilding a set every frame then allocates nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Debug)]
pub enum ObstacleEntry {
    /// [`CircleObstacle`].
    Circle(CircleObstacle),
    /// [`RectObstacle`].
    Rect(RectObstacle),
    /// [`DefenseAreaObstacle`].
    DefenseArea(DefenseAreaObstacle),
    /// [`FieldBorderObstacle`].
    FieldBorder(FieldBorderObstacle),
    /// [`BallRestrictionObstacle`].
    BallRestriction(BallRestrictionObstacle),
    /// [`RuleZoneObstacle`].
    RuleZone(RuleZoneObstacle),
    /// [`OwnRobotObstacle`].
    OwnRobot(OwnRobotObstacle),
    /// [`OpponentObstacle`].
    Opponent(OpponentObstacle),
    /// [`BallObstacle`].
    Ball(BallObstacle),
    /// Any other [`Obstacle`].
    Custom(Box<dyn Obstacle>),
}

impl ObstacleEntry {
    /// The obstacle as a trait object.
    #[inline]
    pub fn as_obstacle(&self) -> &dyn Obstacle {
        match self {
            ObstacleEntry::Circle(o) => o,
            ObstacleEntry::Rect(o) => o,
            ObstacleEntry::DefenseArea(o) => o,
            ObstacleEntry::FieldBorder(o) => o,
            ObstacleEntry::BallRestriction(o) => o,
            ObstacleEntry::RuleZone(o) => o,
            ObstacleEntry::OwnRobot(o) => o,
            ObstacleEntry::Opponent(o) => o,
            ObstacleEntry::Ball(o) => o,
            ObstacleEntry::Custom(o) => o.as_ref(),
        }
    }

    /// Where the obstacle is at `t` (s), dispatched without a virtual call for built-ins.
    #[inline]
    pub fn shape_at(&self, t: f64) -> Shape {
        match self {
            ObstacleEntry::Circle(o) => o.shape_at(t),
            ObstacleEntry::Rect(o) => o.shape_at(t),
            ObstacleEntry::DefenseArea(o) => o.shape_at(t),
            ObstacleEntry::FieldBorder(o) => o.shape_at(t),
            ObstacleEntry::BallRestriction(o) => o.shape_at(t),
            ObstacleEntry::RuleZone(o) => o.shape_at(t),
            ObstacleEntry::OwnRobot(o) => o.shape_at(t),
            ObstacleEntry::Opponent(o) => o.shape_at(t),
            ObstacleEntry::Ball(o) => o.shape_at(t),
            ObstacleEntry::Custom(o) => o.shape_at(t),
        }
    }

    /// Whether the obstacle never moves (its shape is the same at every time).
    #[inline]
    pub fn is_static(&self) -> bool {
        matches!(
            self,
            ObstacleEntry::Circle(_)
                | ObstacleEntry::Rect(_)
                | ObstacleEntry::DefenseArea(_)
                | ObstacleEntry::FieldBorder(_)
                | ObstacleEntry::BallRestriction(_)
                | ObstacleEntry::RuleZone(_)
        )
    }
}

/// The obstacles of one frame, shared read-only (`Sync`) by the planners of a team.
#[derive(Debug, Default)]
pub struct ObstacleSet {
    items: Vec<ObstacleEntry>,
    steps: StepSamples,
}

/// Every obstacle of the set at the collision steps `t = k dt`, `k < n_steps`:
/// `shapes[k * len + e]`, sampled once for all the planners of a team ([`ObstacleSet::sample_steps`]).
/// `n_steps == 0`: none (any change of the set forgets them).
#[derive(Debug, Default)]
struct StepSamples {
    dt: f64,
    n_steps: usize,
    shapes: Vec<Shape>,
}

impl ObstacleSet {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// An empty set with room for `n` obstacles.
    pub fn with_capacity(n: usize) -> Self {
        ObstacleSet {
            items: Vec::with_capacity(n),
            steps: StepSamples::default(),
        }
    }

    /// Adds an obstacle (built-in ones without allocation once capacity is there).
    pub fn push(&mut self, o: impl Obstacle + 'static) {
        self.steps.n_steps = 0;
        self.items.push(o.into_entry());
    }

    /// Adds an already boxed obstacle.
    pub fn push_boxed(&mut self, o: Box<dyn Obstacle>) {
        self.steps.n_steps = 0;
        self.items.push(ObstacleEntry::Custom(o));
    }

    /// Removes all obstacles, keeping the capacity.
    pub fn clear(&mut self) {
        self.steps.n_steps = 0;
        self.items.clear();
    }

    /// Number of obstacles.
    pub fn len(&self) -> usize {
        self.items.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    /// The stored entries.
    pub fn entries(&self) -> &[ObstacleEntry] {
        &self.items
    }

    /// The obstacles.
    pub fn iter(&self) -> impl Iterator<Item = &dyn Obstacle> {
        self.items.iter().map(|e| e.as_obstacle())
    }

    /// Samples every obstacle once at the collision steps of `params` (`t = 0, dt, ...` up
    /// to the lookahead), for all the planners that then plan against this set with
    /// [`PlannerParams::batched_stepping`]: they read these samples instead of asking
    /// every obstacle again (the same shapes). Invalid parameters: nothing is sampled.
    /// Any change of the set forgets the samples. Allocates only to grow.
    ///
    /// [`PlannerParams::batched_stepping`]: crate::PlannerParams::batched_stepping
    pub fn sample_steps(&mut self, params: &crate::PlannerParams) {
        self.steps.n_steps = 0;
        if params.validate().is_err() {
            return;
        }
        let n_steps = crate::obstacle_samples::SampledObstacles::steps_of(params);
        let n = self.items.len();
        self.steps.shapes.clear();
        self.steps.shapes.resize(n_steps * n, Shape::Empty);
        for k in 0..n_steps {
            let t = k as f64 * params.collision_step;
            for (e, item) in self.items.iter().enumerate() {
                self.steps.shapes[k * n + e] = item.shape_at(t);
            }
        }
        self.steps.dt = params.collision_step;
        self.steps.n_steps = n_steps;
    }

    /// The samples of [`Self::sample_steps`], if they were taken at step `dt` (s) for
    /// `n_steps` steps: `shapes[k * len + e]`.
    pub(crate) fn step_samples(&self, dt: f64, n_steps: usize) -> Option<&[Shape]> {
        let s = &self.steps;
        (s.n_steps == n_steps && n_steps > 0 && s.dt == dt).then_some(&s.shapes[..])
    }

    /// Replaces the entry of our robot `o.id` (an [`OwnRobotObstacle`]) by `o`, in its
    /// place, and re-samples its shapes at the collision steps when [`Self::sample_steps`]
    /// was taken (the other samples stay). Returns whether the set had that robot.
    /// Allocates nothing.
    pub fn replace_own_robot(&mut self, o: OwnRobotObstacle) -> bool {
        let n = self.items.len();
        let found = self
            .items
            .iter()
            .position(|e| matches!(e, ObstacleEntry::OwnRobot(own) if own.id == o.id));
        let Some(e) = found else {
            return false;
        };
        self.items[e] = ObstacleEntry::OwnRobot(o);
        let s = &mut self.steps;
        for k in 0..s.n_steps {
            s.shapes[k * n + e] = o.shape_at(k as f64 * s.dt);
        }
        true
    }

    /// Whether `point` (m) collides with any obstacle at `t` (s).
    pub fn colliding(&self, point: DVec2, t: f64) -> bool {
        self.items.iter().any(|e| e.shape_at(t).contains(point))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sslplan_world::Rect;

    fn rect() -> Rect {
        Rect::from_corners(DVec2::new(-1.0, -0.5), DVec2::new(2.0, 1.5))
    }

    #[test]
    fn the_set_is_sync_and_rebuilds_without_losing_capacity() {
        fn assert_sync<T: Sync + Send>() {}
        assert_sync::<ObstacleSet>();
        let mut s = ObstacleSet::with_capacity(4);
        s.push(CircleObstacle::new(DVec2::ZERO, 1.0));
        s.push(RectObstacle::new(rect()));
        assert_eq!(s.len(), 2);
        assert!(s.colliding(DVec2::new(0.5, 0.0), 0.0));
        s.clear();
        assert!(s.is_empty());
        assert!(!s.colliding(DVec2::new(0.5, 0.0), 0.0));
    }

    #[test]
    fn a_replaced_own_robot_is_sampled_as_a_fresh_set_samples_it() {
        use sslplan_trajectory::{Composed2d, Limits, Traj2d};
        let l = Limits {
            vmax: 3.0,
            amax: 3.0,
        };
        let traj =
            |a: DVec2, b: DVec2| Composed2d::single(Traj2d::new(a, DVec2::ZERO, b, l).unwrap());
        let build = |own1: OwnRobotObstacle| {
            let mut s = ObstacleSet::new();
            s.push(CircleObstacle::new(DVec2::ZERO, 0.5));
            s.push(OwnRobotObstacle::standing(0, DVec2::new(1.0, 1.0)));
            s.push(own1);
            s.push(RectObstacle::new(rect()));
            s
        };
        let params = crate::PlannerParams::default();
        let old = OwnRobotObstacle::new(1, traj(DVec2::new(-2.0, 0.0), DVec2::new(2.0, 0.0)), 0.3);
        let mut new =
            OwnRobotObstacle::new(1, traj(DVec2::new(0.0, -2.0), DVec2::new(0.0, 3.0)), 0.0);
        new.margin_base = 0.07;
        let mut replaced = build(old);
        replaced.sample_steps(&params);
        assert!(replaced.replace_own_robot(new));
        let mut fresh = build(new);
        fresh.sample_steps(&params);
        let n = crate::obstacle_samples::SampledObstacles::steps_of(&params);
        let (a, b) = (
            replaced.step_samples(params.collision_step, n).unwrap(),
            fresh.step_samples(params.collision_step, n).unwrap(),
        );
        assert_eq!(a, b);
        assert!(matches!(replaced.entries()[2], ObstacleEntry::OwnRobot(o) if o == new));
        // A robot the set does not have: nothing changes.
        assert!(!replaced.replace_own_robot(OwnRobotObstacle::standing(9, DVec2::ZERO)));
        assert_eq!(replaced.len(), 4);
    }
}

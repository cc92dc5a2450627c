//! The obstacles of one frame ([`ObstacleSet`]), stored inline for the built-in kinds.

use super::{
    BallObstacle, BallRestrictionObstacle, CircleObstacle, DefenseAreaObstacle,
    FieldBorderObstacle, Obstacle, OpponentObstacle, OwnRobotObstacle, RectObstacle,
    RuleZoneObstacle, Shape,
};
use crate::obstacle_samples::{is_circle, CircleSoa, WINDOW};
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

    /// A time (s from the planning call) from which [`Self::shape_at`] gives the same
    /// shape, bit for bit, at every later time: 0 for the static ones, `None` when not
    /// known (the shape may change at any time).
    #[inline]
    pub fn at_rest_from(&self) -> Option<f64> {
        match self {
            ObstacleEntry::OwnRobot(o) => o.at_rest_from(),
            ObstacleEntry::Opponent(o) => o.at_rest_from(),
            e if e.is_static() => Some(0.0),
            _ => None,
        }
    }

    /// Shapes at the collision steps `t = k dt`, `k < n_steps`, passed to `put(k, shape)`:
    /// [`Self::shape_at`] at every step until [`Self::at_rest_from`], then the shape of the
    /// first step at rest again (the same shapes, with fewer evaluations).
    #[inline]
    pub fn shapes_at_steps(&self, dt: f64, n_steps: usize, mut put: impl FnMut(usize, Shape)) {
        self.shape_runs_at_steps(dt, n_steps, |k0, k1, shape| {
            (k0..k1).for_each(|k| put(k, shape));
        });
    }

    /// [`Self::shapes_at_steps`] as runs: `put(k0, k1, shape)` for the steps
    /// `k0 <= k < k1` of one shape (one step each until the obstacle rests, then the rest).
    #[inline]
    pub(crate) fn shape_runs_at_steps(
        &self,
        dt: f64,
        n_steps: usize,
        mut put: impl FnMut(usize, usize, Shape),
    ) {
        let rest = self.at_rest_from().unwrap_or(f64::INFINITY);
        let mut k = 0;
        while k < n_steps && (k as f64 * dt) < rest {
            put(k, k + 1, self.shape_at(k as f64 * dt));
            k += 1;
        }
        if k < n_steps {
            put(k, n_steps, self.shape_at(k as f64 * dt));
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
    /// The circle obstacles among them (in entry order) as coordinate arrays with their
    /// boxes per window, shared read-only by the team's planners (each with a mask of the
    /// circles that count for it).
    circles: CircleSoa,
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
    /// every obstacle again (the same shapes), and its circles as coordinate arrays with
    /// their window boxes, which they read through a mask of the circles that count for
    /// them instead of copying them. Invalid parameters: nothing is sampled.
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
        let n_windows = n_steps.div_ceil(WINDOW);
        let (shapes, circles) = (&mut self.steps.shapes, &mut self.steps.circles);
        let n_circles = self.items.iter().filter(|e| is_circle(e)).count();
        circles.reset(n_steps, n_windows, n_circles);
        circles.kind.clear();
        let mut j = 0;
        for (e, item) in self.items.iter().enumerate() {
            let circle = is_circle(item);
            if circle {
                circles.kind.push(item.as_obstacle().kind());
            }
            item.shape_runs_at_steps(params.collision_step, n_steps, |k0, k1, s| {
                (k0..k1).for_each(|k| shapes[k * n + e] = s);
                if circle {
                    circles.put_run(n_windows, k0, k1, j, s);
                }
            });
            j += circle as usize;
        }
        self.steps.dt = params.collision_step;
        self.steps.n_steps = n_steps;
    }

    /// The circles of [`Self::sample_steps`] as coordinate arrays, if they were taken at
    /// step `dt` (s) for `n_steps` steps.
    pub(crate) fn step_circles(&self, dt: f64, n_steps: usize) -> Option<&CircleSoa> {
        self.step_samples(dt, n_steps).map(|_| &self.steps.circles)
    }

    /// The circles of [`Self::sample_steps`] as coordinate arrays, if there are samples.
    pub(crate) fn step_circles_any(&self) -> Option<&CircleSoa> {
        (self.steps.n_steps > 0).then_some(&self.steps.circles)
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
        if s.n_steps > 0 {
            // Its column of the shared circles, boxes and all.
            let j = self.items[..e].iter().filter(|x| is_circle(x)).count();
            let n_windows = s.n_steps.div_ceil(WINDOW);
            s.circles.reset_boxes_of(n_windows, j);
            for k in 0..s.n_steps {
                s.circles.put(n_windows, k, j, s.shapes[k * n + e]);
            }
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

    use proptest::prelude::*;
    use sslplan_trajectory::{Composed2d, Limits, TimeWarp, Traj2d};

    proptest! {
        /// The shapes sampled only until the obstacle rests are `shape_at` at every step,
        /// computed here one by one: our robots on one- and two-part trajectories (some
        /// slowed, some ending within the steps or before them), opponents, a rectangle.
        #[test]
        fn shapes_at_steps_are_shape_at_every_step(
            p0 in (-4.0f64..4.0, -3.0f64..3.0), v0 in (-2.0f64..2.0, -2.0f64..2.0),
            p1 in (-4.0f64..4.0, -3.0f64..3.0), p2 in (-4.0f64..4.0, -3.0f64..3.0),
            t_s in 0.0f64..2.0, two in proptest::bool::ANY, warp in 0usize..3,
            offset in -1.0f64..6.0, dt in 0.02f64..0.3, n_steps in 1usize..80,
            horizon in -0.1f64..1.0,
        ) {
            let lim = Limits { vmax: 2.5, amax: 3.0 };
            let (p0, v0) = (DVec2::new(p0.0, p0.1), DVec2::new(v0.0, v0.1));
            let (p1, p2) = (DVec2::new(p1.0, p1.1), DVec2::new(p2.0, p2.1));
            let first = Traj2d::new(p0, v0, p1, lim).unwrap();
            let mut traj = if two {
                Composed2d::new(first, t_s, p2, lim).unwrap()
            } else {
                Composed2d::single(first)
            };
            if let (1, Some(w)) = (warp, TimeWarp::new(0.4, 3.0)) {
                traj = traj.slowed(w);
            }
            let mut set = ObstacleSet::new();
            set.push(OwnRobotObstacle::new(1, traj, offset));
            set.push(OwnRobotObstacle::standing(2, p1));
            let mut opponent = OpponentObstacle::new(p2, v0);
            opponent.horizon = horizon;
            set.push(opponent);
            set.push(RectObstacle::new(rect()));
            for e in set.entries() {
                let mut got = vec![Shape::Empty; n_steps];
                e.shapes_at_steps(dt, n_steps, |k, s| got[k] = s);
                for (k, g) in got.iter().enumerate() {
                    prop_assert_eq!(*g, e.shape_at(k as f64 * dt), "step {}", k);
                }
            }
            // The standing robot rests from the start.
            prop_assert!(set.entries()[1].at_rest_from().unwrap() < 1e-5);
        }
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
        // The shared circles too: coordinates, kinds and window boxes.
        let (ca, cb) = (
            replaced.step_circles(params.collision_step, n).unwrap(),
            fresh.step_circles(params.collision_step, n).unwrap(),
        );
        assert_eq!(ca.n_circles, 3);
        assert_eq!(ca, cb);
        assert!(matches!(replaced.entries()[2], ObstacleEntry::OwnRobot(o) if o == new));
        // A robot the set does not have: nothing changes.
        assert!(!replaced.replace_own_robot(OwnRobotObstacle::standing(9, DVec2::ZERO)));
        assert_eq!(replaced.len(), 4);
    }
}

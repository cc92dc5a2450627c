//! Time-dependent obstacles (design paper, section 2.5).
//!
//! Every obstacle answers where it is at a time `t` (s from the planning call) as a
//! [`Shape`]; [`Obstacle::colliding`] and [`Obstacle::distance`] follow from it. The planner
//! treats the planning robot as a point, so every obstacle already includes the planning
//! robot's radius ([`ROBOT_RADIUS`]) in its size: a robot-robot obstacle has radius
//! `2 * ROBOT_RADIUS = 0.18 m` plus a margin.
//!
//! Built-in obstacles:
//! * static: [`CircleObstacle`], [`RectObstacle`], [`DefenseAreaObstacle`] (rectangle plus a
//!   margin), [`FieldBorderObstacle`] (everything outside the field minus a margin),
//!   [`BallRestrictionObstacle`] (the circle around the ball, for example 0.5 m in STOP);
//! * [`OwnRobotObstacle`]: one of our robots along its planned [`Composed2d`], with a margin
//!   growing with its speed, and its place in the priority map (section 2.6);
//! * [`OpponentObstacle`]: a circle moved along the opponent's velocity whose radius grows
//!   with a fixed-acceleration motion model, up to a horizon;
//! * [`BallObstacle`]: the ball along the two-phase [`BallModel`] trajectory.
//!
//! An [`ObstacleSet`] holds the obstacles of one frame; it is `Sync`, built once per frame
//! and shared read-only by the planners of all robots of a team. [`ObstacleSet::clear`] keeps
//! its capacity, so rebuilding it every frame with built-in obstacles allocates nothing.

use glam::DVec2;
use sslplan_trajectory::{Composed2d, MAX_MAGNITUDE};
use sslplan_world::{BallModel, BallTrajectory, Rect, RobotId, BALL_RADIUS, ROBOT_RADIUS};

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

/// One of our robots, along its planned trajectory (section 2.5): a circle at the
/// trajectory's position at `time_offset + t` with radius `radius + margin_base +
/// margin_per_speed * speed`. After its end the robot stays at the trajectory's target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OwnRobotObstacle {
    /// Its id (the planner skips the obstacle with its own request's id).
    pub id: RobotId,
    /// Priority when planner-controlled (higher is more important), `None` when it never
    /// yields (it is then never neglected).
    pub priority: Option<u32>,
    /// Its trajectory.
    pub trajectory: Composed2d,
    /// How far along the trajectory the robot is at the planning call's time 0 (s).
    pub time_offset: f64,
    /// Radius (m), both robots' radii: default `2 * ROBOT_RADIUS = 0.18`.
    pub radius: f64,
    /// Constant margin (m). Default 0.01.
    pub margin_base: f64,
    /// Margin per speed on the trajectory (s = m per m/s). Default 0.05.
    pub margin_per_speed: f64,
}

impl OwnRobotObstacle {
    /// Default radius (m): both robots' radii.
    pub const DEFAULT_RADIUS: f64 = 2.0 * ROBOT_RADIUS;
    /// Default constant margin (m).
    pub const DEFAULT_MARGIN_BASE: f64 = 0.01;
    /// Default margin per speed (m per m/s).
    pub const DEFAULT_MARGIN_PER_SPEED: f64 = 0.05;

    /// Robot `id` on `trajectory`, `time_offset` s along it, never neglected.
    pub fn new(id: RobotId, trajectory: Composed2d, time_offset: f64) -> Self {
        OwnRobotObstacle {
            id,
            priority: None,
            trajectory,
            time_offset,
            radius: Self::DEFAULT_RADIUS,
            margin_base: Self::DEFAULT_MARGIN_BASE,
            margin_per_speed: Self::DEFAULT_MARGIN_PER_SPEED,
        }
    }

    /// A robot standing at `pos` (m), never neglected. A non-finite coordinate is taken as 0
    /// and one beyond [`MAX_MAGNITUDE`] (1e6 m) as that magnitude, so this never fails.
    pub fn standing(id: RobotId, pos: DVec2) -> Self {
        Self::new(id, Composed2d::single(rest_at(pos)), 0.0)
    }

    /// Marks it planner-controlled with `priority` (higher is more important): planners of
    /// robots with a higher priority neglect it.
    pub fn with_priority(mut self, priority: u32) -> Self {
        self.priority = Some(priority);
        self
    }
}

/// A trajectory resting at `pos`: non-finite coordinates are 0, the others are clamped to
/// `±MAX_MAGNITUDE` (what the trajectory generator accepts), so this cannot fail.
fn rest_at(pos: DVec2) -> sslplan_trajectory::Traj2d {
    let coord = |v: f64| {
        if v.is_finite() {
            v.clamp(-MAX_MAGNITUDE, MAX_MAGNITUDE)
        } else {
            0.0
        }
    };
    let pos = DVec2::new(coord(pos.x), coord(pos.y));
    sslplan_trajectory::Traj2d::new(
        pos,
        DVec2::ZERO,
        pos,
        sslplan_trajectory::Limits {
            vmax: 1.0,
            amax: 1.0,
        },
    )
    .expect("positions within MAX_MAGNITUDE and positive limits are valid input")
}

/// An opponent robot under a fixed-acceleration motion model (section 2.5): at time `t` a
/// circle around `pos + vel * t'` of radius `radius + acc * t'^2 / 2`, with
/// `t' = min(t, horizon)`: the area it can reach by accelerating in any direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OpponentObstacle {
    /// Position (m).
    pub pos: DVec2,
    /// Velocity (m/s).
    pub vel: DVec2,
    /// Radius (m), both robots' radii plus a margin: default `2 * ROBOT_RADIUS + 0.005`.
    pub radius: f64,
    /// Acceleration of the motion model (m/s^2). Default 1.0.
    pub acc: f64,
    /// Time after which the circle stops moving and growing (s). Default 0.1: with the
    /// default acceleration the circle grows by 5 mm, to `2 * ROBOT_RADIUS + 0.01`. Larger
    /// reach circles close the gaps of crowded scenes for the whole lookahead, and the
    /// planner then waits in front of them (see the crate's notes).
    pub horizon: f64,
}

impl OpponentObstacle {
    /// Default radius (m).
    pub const DEFAULT_RADIUS: f64 = 2.0 * ROBOT_RADIUS + 0.005;
    /// Default motion-model acceleration (m/s^2).
    pub const DEFAULT_ACC: f64 = 1.0;
    /// Default horizon (s).
    pub const DEFAULT_HORIZON: f64 = 0.1;

    /// An opponent at `pos` (m) moving with `vel` (m/s), default model.
    pub fn new(pos: DVec2, vel: DVec2) -> Self {
        OpponentObstacle {
            pos,
            vel,
            radius: Self::DEFAULT_RADIUS,
            acc: Self::DEFAULT_ACC,
            horizon: Self::DEFAULT_HORIZON,
        }
    }
}

/// The ball along its two-phase trajectory (section 2.5, ER-Force 2016): a circle of
/// `radius` around the ball's position at `t`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallObstacle {
    /// The ball's trajectory.
    pub trajectory: BallTrajectory,
    /// Radius (m): ball plus robot radius plus margin, default `BALL_RADIUS + ROBOT_RADIUS +
    /// 0.02`.
    pub radius: f64,
}

impl BallObstacle {
    /// Default radius (m).
    pub const DEFAULT_RADIUS: f64 = BALL_RADIUS + ROBOT_RADIUS + 0.02;

    /// The ball at `pos` (m) with velocity `vel` (m/s) under `model`.
    pub fn new(model: &BallModel, pos: DVec2, vel: DVec2) -> Self {
        BallObstacle {
            trajectory: model.trajectory(pos, vel),
            radius: Self::DEFAULT_RADIUS,
        }
    }

    /// The ball along an existing trajectory.
    pub fn from_trajectory(trajectory: BallTrajectory) -> Self {
        BallObstacle {
            trajectory,
            radius: Self::DEFAULT_RADIUS,
        }
    }
}

fn finite_or(v: f64, d: f64) -> f64 {
    if v.is_finite() {
        v
    } else {
        d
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

impl Obstacle for OwnRobotObstacle {
    #[inline]
    fn shape_at(&self, t: f64) -> Shape {
        let tt = finite_or(self.time_offset, 0.0).max(0.0) + t.max(0.0);
        let s = self.trajectory.state(tt);
        let margin = finite_or(self.margin_base, 0.0)
            + finite_or(self.margin_per_speed, 0.0) * s.vel.length();
        Shape::Circle {
            center: s.pos,
            radius: (finite_or(self.radius, 0.0) + margin).max(0.0),
        }
    }
    fn kind(&self) -> ObstacleKind {
        ObstacleKind::OwnRobot
    }
    fn robot_tag(&self) -> Option<RobotTag> {
        Some(RobotTag {
            id: self.id,
            priority: self.priority,
        })
    }
    fn into_entry(self) -> ObstacleEntry {
        ObstacleEntry::OwnRobot(self)
    }
}

impl Obstacle for OpponentObstacle {
    #[inline]
    fn shape_at(&self, t: f64) -> Shape {
        let tp = t.clamp(0.0, finite_or(self.horizon, 0.0).max(0.0));
        let pos = if self.pos.is_finite() {
            self.pos
        } else {
            DVec2::ZERO
        };
        let vel = if self.vel.is_finite() {
            self.vel
        } else {
            DVec2::ZERO
        };
        Shape::Circle {
            center: pos + vel * tp,
            radius: (finite_or(self.radius, 0.0)
                + 0.5 * finite_or(self.acc, 0.0).max(0.0) * tp * tp)
                .max(0.0),
        }
    }
    fn kind(&self) -> ObstacleKind {
        ObstacleKind::Opponent
    }
    fn into_entry(self) -> ObstacleEntry {
        ObstacleEntry::Opponent(self)
    }
}

impl Obstacle for BallObstacle {
    #[inline]
    fn shape_at(&self, t: f64) -> Shape {
        Shape::Circle {
            center: self.trajectory.position(t.max(0.0)),
            radius: finite_or(self.radius, 0.0).max(0.0),
        }
    }
    fn kind(&self) -> ObstacleKind {
        ObstacleKind::Ball
    }
    fn into_entry(self) -> ObstacleEntry {
        ObstacleEntry::Ball(self)
    }
}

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
        )
    }
}

/// The obstacles of one frame, shared read-only (`Sync`) by the planners of a team.
#[derive(Debug, Default)]
pub struct ObstacleSet {
    items: Vec<ObstacleEntry>,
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
        }
    }

    /// Adds an obstacle (built-in ones without allocation once capacity is there).
    pub fn push(&mut self, o: impl Obstacle + 'static) {
        self.items.push(o.into_entry());
    }

    /// Adds an already boxed obstacle.
    pub fn push_boxed(&mut self, o: Box<dyn Obstacle>) {
        self.items.push(ObstacleEntry::Custom(o));
    }

    /// Removes all obstacles, keeping the capacity.
    pub fn clear(&mut self) {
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

    /// Whether `point` (m) collides with any obstacle at `t` (s).
    pub fn colliding(&self, point: DVec2, t: f64) -> bool {
        self.items.iter().any(|e| e.shape_at(t).contains(point))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use sslplan_trajectory::{Limits, Traj2d};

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

    #[test]
    fn opponent_reach_circle_follows_the_fixed_acceleration_model() {
        let mut o = OpponentObstacle::new(DVec2::new(1.0, 2.0), DVec2::new(-1.0, 0.5));
        o.acc = 2.0;
        o.horizon = 0.5;
        for (t, tp) in [(0.0, 0.0), (0.2, 0.2), (0.5, 0.5), (2.0, 0.5)] {
            let Shape::Circle { center, radius } = o.shape_at(t) else {
                panic!("circle expected");
            };
            let c = DVec2::new(1.0 - tp, 2.0 + 0.5 * tp);
            assert!((center - c).length() < 1e-12);
            assert!((radius - (o.radius + tp * tp)).abs() < 1e-12);
        }
        assert_eq!(o.kind(), ObstacleKind::Opponent);
    }

    #[test]
    fn own_robot_margin_grows_with_its_speed_and_it_rests_at_the_end() {
        let l = Limits::new(2.0, 2.0).unwrap();
        let traj = Traj2d::new(DVec2::ZERO, DVec2::ZERO, DVec2::new(3.0, 0.0), l).unwrap();
        let o = OwnRobotObstacle::new(4, Composed2d::single(traj), 0.5).with_priority(7);
        for t in [0.0, 0.3, 1.0, 5.0] {
            let Shape::Circle { center, radius } = o.shape_at(t) else {
                panic!("circle expected");
            };
            let s = traj.state(t + 0.5);
            assert!((center - s.pos).length() < 1e-12);
            let want = 0.18 + 0.01 + 0.05 * s.vel.length();
            assert!((radius - want).abs() < 1e-12);
        }
        assert_eq!(
            o.robot_tag(),
            Some(RobotTag {
                id: 4,
                priority: Some(7)
            })
        );
        let standing = OwnRobotObstacle::standing(2, DVec2::new(f64::NAN, 1.0));
        assert!(
            matches!(standing.shape_at(1.0), Shape::Circle { center, .. } if center.is_finite())
        );
    }

    #[test]
    fn ball_obstacle_moves_along_the_two_phase_model() {
        let m = BallModel::default();
        let b = BallObstacle::new(&m, DVec2::ZERO, DVec2::new(4.0, 0.0));
        let tr = m.trajectory(DVec2::ZERO, DVec2::new(4.0, 0.0));
        for t in [0.0, 0.1, 0.5, 2.0] {
            assert!(b.colliding(tr.position(t), t));
            assert!(!b.colliding(tr.position(t) + DVec2::new(0.0, 0.2), t));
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
}

//! Obstacles that move along a model of their motion: our robots along their planned
//! trajectories, opponents under a fixed-acceleration model, the ball on its two-phase model.

use super::{finite_or, Obstacle, ObstacleEntry, ObstacleKind, RobotTag, Shape};
use glam::DVec2;
use sslplan_trajectory::{Composed2d, MAX_MAGNITUDE};
use sslplan_world::{BallModel, BallTrajectory, RobotId, BALL_RADIUS, ROBOT_RADIUS};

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
    /// Set when the robot is one of ours that moves without a plan (modelled like an
    /// opponent): the planner of the robot with this id skips it. Default `None`.
    pub own_id: Option<RobotId>,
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
            own_id: None,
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

impl OwnRobotObstacle {
    /// A time (s from the planning call) from which [`Obstacle::shape_at`] gives the same
    /// shape, bit for bit, at every later time (the robot rests at its target); `None`
    /// while its trajectory is slowed (warped). The 1 us more covers the rounding of
    /// `time_offset + t`.
    pub fn at_rest_from(&self) -> Option<f64> {
        let offset = finite_or(self.time_offset, 0.0).max(0.0);
        let r = self.trajectory.constant_from()? - offset + 1e-6;
        r.is_finite().then_some(r.max(0.0))
    }
}

impl OpponentObstacle {
    /// A time (s from the planning call) from which [`Obstacle::shape_at`] gives the same
    /// shape, bit for bit: the model's horizon (its time is clamped there).
    pub fn at_rest_from(&self) -> Option<f64> {
        Some(finite_or(self.horizon, 0.0).max(0.0))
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
    fn robot_tag(&self) -> Option<RobotTag> {
        self.own_id.map(|id| RobotTag { id, priority: None })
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

#[cfg(test)]
mod tests {
    use super::*;
    use sslplan_trajectory::{Limits, Traj2d};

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
}

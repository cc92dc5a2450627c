//! The world as one team sees it at one moment: what the vision filter produces, what the
//! simulator exposes each tick and what a binding fills from its caller's data. Plain data
//! (SI units, field center at the origin, x along the field length), serde (de)serializable
//! so that a snapshot can be logged and replayed.

use crate::{Field, RobotId, Team};
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// One robot as seen (SI units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RobotSnapshot {
    /// Its team.
    pub team: Team,
    /// Its id within the team (0..=15 in the SSL).
    pub id: RobotId,
    /// Position (m).
    pub pos: DVec2,
    /// Velocity (m/s).
    #[serde(default)]
    pub vel: DVec2,
    /// Orientation (rad, counter-clockwise from +x).
    #[serde(default)]
    pub orientation: f64,
    /// Angular velocity (rad/s).
    #[serde(default)]
    pub angular_vel: f64,
}

impl RobotSnapshot {
    /// A robot of `team` with `id` at `pos` (m), at rest, facing +x.
    pub fn at_rest(team: Team, id: RobotId, pos: DVec2) -> Self {
        RobotSnapshot {
            team,
            id,
            pos,
            vel: DVec2::ZERO,
            orientation: 0.0,
            angular_vel: 0.0,
        }
    }

    /// With velocity `vel` (m/s).
    pub fn with_vel(mut self, vel: DVec2) -> Self {
        self.vel = vel;
        self
    }
}

/// The ball as seen (SI units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BallSnapshot {
    /// Position on the ground (m).
    pub pos: DVec2,
    /// Velocity (m/s).
    #[serde(default)]
    pub vel: DVec2,
}

/// The referee state as far as it matters for motion. `Halt`: every robot stops. `Stop`:
/// robots keep off the ball and drive slowly. `Play`: no constraint beyond the field.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum GameState {
    /// Every robot must stand still (SSL rules: HALT).
    Halt,
    /// Robots keep 0.5 m from the ball and drive at most 1.5 m/s (SSL rules: STOP).
    Stop,
    /// Normal play (also free play without a referee).
    #[default]
    Play,
}

/// Everything a team planner needs of the world at one moment (SI units).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WorldSnapshot {
    /// Time of the snapshot (s, monotonic; the vision clock in play).
    pub time: f64,
    /// The field.
    pub field: Field,
    /// Robots of both teams.
    pub robots: Vec<RobotSnapshot>,
    /// The ball, if seen.
    #[serde(default)]
    pub ball: Option<BallSnapshot>,
    /// The referee state that matters for motion.
    #[serde(default)]
    pub game: GameState,
}

impl WorldSnapshot {
    /// An empty snapshot of `field` at `time` (s): no robots, no ball, normal play.
    pub fn new(time: f64, field: Field) -> Self {
        WorldSnapshot {
            time,
            field,
            robots: Vec::new(),
            ball: None,
            game: GameState::Play,
        }
    }

    /// The robot of `team` with `id`, if seen.
    pub fn robot(&self, team: Team, id: RobotId) -> Option<&RobotSnapshot> {
        self.robots.iter().find(|r| r.team == team && r.id == id)
    }

    /// Empties the snapshot for reuse at `time` (s), keeping the robot buffer's capacity.
    pub fn clear(&mut self, time: f64) {
        self.time = time;
        self.robots.clear();
        self.ball = None;
    }
}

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

/// The referee state as far as it matters for motion (SSL rules 2025, section 5 "Game
/// States"). The motion constraints of each state are the team model's; see
/// `sslplan_planner::team` and the README's table "Game states and their motion constraints".
/// States with a ball constraint "until the ball moves" (kick-off, free kick, penalty) are
/// the caller's to end: it switches to [`GameState::Play`] once the ball has moved (the rules:
/// 0.05 m).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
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
    /// Ball placement by `by` to `target` (m): the other robots keep 0.5 m from the ball,
    /// the target and the segment between them (SSL rules: ball placement).
    BallPlacement {
        /// The placing team.
        by: Team,
        /// Where the ball is to be placed (m).
        target: glam::DVec2,
    },
    /// Kick-off of `by`, from PREPARE_KICKOFF until the ball moves: robots in their own
    /// half and outside the center circle, except the kicker of `by` (SSL rules: kick-off).
    Kickoff {
        /// The kicking team.
        by: Team,
    },
    /// Free kick of `by` until the ball moves: the other team keeps 0.5 m from the ball
    /// (SSL rules: free kick).
    FreeKick {
        /// The kicking team.
        by: Team,
    },
    /// Penalty kick of `by`, from PREPARE_PENALTY until the ball moves: every robot but the
    /// kicker and the defending goalkeeper 1 m behind the ball, the goalkeeper on its goal
    /// line (SSL rules: penalty kick).
    Penalty {
        /// The kicking team.
        by: Team,
    },
    /// Timeout, half time, the game's end or any break: robots stop as in HALT unless the
    /// team model allows free movement.
    Stopped,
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
    /// Whether blue defends the goal at positive x (the referee's
    /// `blue_team_on_positive_half`); default false: blue's goal at negative x.
    #[serde(default)]
    pub blue_on_positive_half: bool,
    /// Blue's goalkeeper id, if the referee named one.
    #[serde(default)]
    pub blue_goalkeeper: Option<RobotId>,
    /// Yellow's goalkeeper id, if the referee named one.
    #[serde(default)]
    pub yellow_goalkeeper: Option<RobotId>,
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
            blue_on_positive_half: false,
            blue_goalkeeper: None,
            yellow_goalkeeper: None,
        }
    }

    /// The sign of the x coordinate of `team`'s own goal: +1.0 when it defends the
    /// positive half, -1.0 otherwise.
    pub fn own_goal_sign(&self, team: Team) -> f64 {
        if (team == Team::Blue) == self.blue_on_positive_half {
            1.0
        } else {
            -1.0
        }
    }

    /// `team`'s goalkeeper id, if named.
    pub fn goalkeeper(&self, team: Team) -> Option<RobotId> {
        match team {
            Team::Blue => self.blue_goalkeeper,
            Team::Yellow => self.yellow_goalkeeper,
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

//! Robots: ids, teams and the specs of the paper's robot generations (table 1).

use serde::{Deserialize, Serialize};
use sslplan_trajectory::Limits;

/// Robot radius (m): SSL robots are at most 0.18 m in diameter.
pub const ROBOT_RADIUS: f64 = 0.09;
/// Ball radius (m): the SSL golf ball, 43 mm diameter.
pub const BALL_RADIUS: f64 = 0.0215;

/// A robot id as SSL-Vision reports it (0..=15 per team).
pub type RobotId = u32;

/// The two teams, as the league names them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Team {
    /// The blue team.
    Blue,
    /// The yellow team.
    Yellow,
}

impl Team {
    /// The other team.
    pub fn opponent(self) -> Team {
        match self {
            Team::Blue => Team::Yellow,
            Team::Yellow => Team::Blue,
        }
    }
}

/// The physical data of one robot generation, with the motion limits the planner uses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotSpec {
    /// Name of the generation, for example `"v2019"`.
    pub name: &'static str,
    /// Radius (m).
    pub radius: f64,
    /// Height (m).
    pub height: f64,
    /// Mass (kg).
    pub mass: f64,
    /// Maximum straight kick speed (m/s).
    pub max_kick_speed: f64,
    /// Approximate chip kick distance (m).
    pub chip_distance: f64,
    /// Translational limits (m/s, m/s^2) the planner uses by default.
    pub limits: Limits,
    /// Rotational limits (rad/s, rad/s^2).
    pub rot_limits: Limits,
}

impl RobotSpec {
    /// TIGERs v2016 (paper, table 1): 179 mm x 146 mm, 2.5 kg, straight kick 8 m/s, chip 2.5 m.
    pub const V2016: RobotSpec = RobotSpec {
        name: "v2016",
        radius: 0.0895,
        height: 0.146,
        mass: 2.5,
        max_kick_speed: 8.0,
        chip_distance: 2.5,
        limits: Limits {
            vmax: 3.0,
            amax: 3.0,
        },
        rot_limits: Limits {
            vmax: 10.0,
            amax: 30.0,
        },
    };

    /// TIGERs v2019 (paper, table 1): 178 mm x 146 mm, 2.5 kg, straight kick 8.5 m/s, chip 3 m.
    pub const V2019: RobotSpec = RobotSpec {
        name: "v2019",
        radius: 0.089,
        height: 0.146,
        mass: 2.5,
        max_kick_speed: 8.5,
        chip_distance: 3.0,
        limits: Limits {
            vmax: 3.0,
            amax: 3.0,
        },
        rot_limits: Limits {
            vmax: 10.0,
            amax: 30.0,
        },
    };

    /// The spec of a generation by name (`"v2016"` or `"v2019"`).
    pub fn by_name(name: &str) -> Option<RobotSpec> {
        match name {
            "v2016" => Some(Self::V2016),
            "v2019" => Some(Self::V2019),
            _ => None,
        }
    }
}

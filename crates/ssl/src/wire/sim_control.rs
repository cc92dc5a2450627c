//! The simulation protocol's simulator control: teleporting the ball and robots, and the
//! simulation speed (metres and m/s on the wire).

use super::{coord, f, robot_id, WireError};
use crate::proto;
use glam::DVec2;
use prost::Message;
use sslplan_world::{RobotId, Team};

/// Teleport a robot (SI; `None` keeps the current value).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TeleportRobot {
    /// Team.
    pub team: Team,
    /// Robot id.
    pub id: RobotId,
    /// New position (m).
    pub pos: Option<DVec2>,
    /// New orientation (rad).
    pub orientation: Option<f64>,
    /// New velocity (m/s).
    pub vel: Option<DVec2>,
    /// New angular velocity (rad/s).
    pub angular: Option<f64>,
    /// Whether the robot is on the field (`Some(false)` removes it).
    pub present: Option<bool>,
}

/// Teleport the ball (SI; `None` keeps the current value).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TeleportBall {
    /// New position (m).
    pub pos: Option<DVec2>,
    /// New velocity (m/s).
    pub vel: Option<DVec2>,
}

/// A decoded `SimulatorCommand` (SI). Configuration parts are not modelled.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SimControl {
    /// Ball teleport.
    pub ball: Option<TeleportBall>,
    /// Robot teleports.
    pub robots: Vec<TeleportRobot>,
    /// Simulation speed factor (1 = real time).
    pub simulation_speed: Option<f64>,
}

fn pair(field: &'static str, x: Option<f32>, y: Option<f32>) -> Result<Option<DVec2>, WireError> {
    match (x, y) {
        (Some(x), Some(y)) => Ok(Some(DVec2::new(
            coord(field, f64::from(x))?,
            coord(field, f64::from(y))?,
        ))),
        (None, None) => Ok(None),
        _ => Err(WireError::Implausible {
            field,
            value: f64::NAN,
        }),
    }
}

/// Decodes a simulation-protocol `SimulatorCommand`.
pub fn decode_simulator_command(bytes: &[u8]) -> Result<SimControl, WireError> {
    let m =
        proto::SimulatorCommand::decode(bytes).map_err(|e| WireError::Malformed(e.to_string()))?;
    let Some(c) = m.control else {
        return Ok(SimControl::default());
    };
    let ball = match c.teleport_ball {
        Some(b) => Some(TeleportBall {
            pos: pair("teleport_ball.pos", b.x, b.y)?,
            vel: pair("teleport_ball.vel", b.vx, b.vy)?,
        }),
        None => None,
    };
    let mut robots = Vec::with_capacity(c.teleport_robot.len());
    for r in &c.teleport_robot {
        let team = match proto::Team::try_from(r.id.team.unwrap_or(0)) {
            Ok(proto::Team::Blue) => Team::Blue,
            Ok(proto::Team::Yellow) => Team::Yellow,
            _ => {
                return Err(WireError::Implausible {
                    field: "teleport_robot.id.team",
                    value: f64::from(r.id.team.unwrap_or(0)),
                })
            }
        };
        robots.push(TeleportRobot {
            team,
            id: robot_id(r.id.id.unwrap_or(u32::MAX))?,
            pos: pair("teleport_robot.pos", r.x, r.y)?,
            orientation: r
                .orientation
                .map(|o| f("teleport_robot.orientation", o))
                .transpose()?,
            vel: pair("teleport_robot.vel", r.v_x, r.v_y)?,
            angular: r
                .v_angular
                .map(|o| f("teleport_robot.v_angular", o))
                .transpose()?,
            present: r.present,
        });
    }
    let simulation_speed = match c.simulation_speed {
        Some(s) if (0.0..=100.0).contains(&s) => Some(f64::from(s)),
        Some(s) => {
            return Err(WireError::Implausible {
                field: "simulation_speed",
                value: f64::from(s),
            })
        }
        None => None,
    };
    Ok(SimControl {
        ball,
        robots,
        simulation_speed,
    })
}

/// Encodes a simulator command (teleports, speed) as the simulation protocol's
/// `SimulatorCommand`.
pub fn encode_simulator_command(c: &SimControl) -> Vec<u8> {
    let team = |t: Team| match t {
        Team::Blue => proto::Team::Blue as i32,
        Team::Yellow => proto::Team::Yellow as i32,
    };
    let msg = proto::SimulatorCommand {
        control: Some(proto::SimulatorControl {
            teleport_ball: c.ball.map(|b| proto::TeleportBall {
                x: b.pos.map(|p| p.x as f32),
                y: b.pos.map(|p| p.y as f32),
                vx: b.vel.map(|v| v.x as f32),
                vy: b.vel.map(|v| v.y as f32),
                ..Default::default()
            }),
            teleport_robot: c
                .robots
                .iter()
                .map(|r| proto::TeleportRobot {
                    id: proto::RobotId {
                        id: Some(r.id),
                        team: Some(team(r.team)),
                    },
                    x: r.pos.map(|p| p.x as f32),
                    y: r.pos.map(|p| p.y as f32),
                    orientation: r.orientation.map(|o| o as f32),
                    v_x: r.vel.map(|v| v.x as f32),
                    v_y: r.vel.map(|v| v.y as f32),
                    v_angular: r.angular.map(|w| w as f32),
                    present: r.present,
                    by_force: None,
                })
                .collect(),
            simulation_speed: c.simulation_speed.map(|s| s as f32),
        }),
        config: None,
    };
    msg.encode_to_vec()
}

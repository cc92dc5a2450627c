//! The simulation protocol's robot control: how each robot is told to move, kick and dribble
//! (m/s, rad/s on the wire already).

use super::{f, robot_id, WireError};
use crate::proto;
use glam::DVec2;
use prost::Message;
use sslplan_world::RobotId;

/// How a robot is told to move (SI: m/s, rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Motion {
    /// In the robot's frame: forward (m/s), left (m/s), angular (rad/s, counter-clockwise).
    Local {
        /// Forward speed (m/s).
        forward: f64,
        /// Speed to the left (m/s).
        left: f64,
        /// Angular velocity (rad/s).
        angular: f64,
    },
    /// In the field frame (m/s, rad/s).
    Global {
        /// Velocity (m/s).
        vel: DVec2,
        /// Angular velocity (rad/s).
        angular: f64,
    },
    /// Wheel speeds (rad/s): front right, back right, back left, front left.
    Wheels([f64; 4]),
}

impl Motion {
    /// Standing still.
    pub const STOP: Motion = Motion::Local {
        forward: 0.0,
        left: 0.0,
        angular: 0.0,
    };

    /// The motion as a field-frame velocity and angular velocity for a robot facing
    /// `orientation` (rad). Wheel speeds are not converted (`None`).
    pub fn to_global(&self, orientation: f64) -> Option<(DVec2, f64)> {
        match *self {
            Motion::Local {
                forward,
                left,
                angular,
            } => Some((
                DVec2::from_angle(orientation).rotate(DVec2::new(forward, left)),
                angular,
            )),
            Motion::Global { vel, angular } => Some((vel, angular)),
            Motion::Wheels(_) => None,
        }
    }

    /// The motion in the robot frame (forward, left, angular) for a robot facing
    /// `orientation` (rad). Wheel speeds are not converted (`None`).
    pub fn to_local(&self, orientation: f64) -> Option<(f64, f64, f64)> {
        let (v, w) = self.to_global(orientation)?;
        let l = DVec2::from_angle(-orientation).rotate(v);
        Some((l.x, l.y, w))
    }
}

/// One robot's command (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotCmd {
    /// Robot id.
    pub id: RobotId,
    /// Motion, if any (a command without one leaves the robot's motion to the simulator).
    pub motion: Option<Motion>,
    /// Kick speed (m/s), 0 for no kick.
    pub kick_speed: f64,
    /// Kick angle (degrees on the wire of the simulation protocol; 0 = straight).
    pub kick_angle: f64,
    /// Dribbler speed (rpm).
    pub dribbler_speed: f64,
}

impl RobotCmd {
    /// A command that only moves the robot.
    pub fn moving(id: RobotId, motion: Motion) -> Self {
        RobotCmd {
            id,
            motion: Some(motion),
            kick_speed: 0.0,
            kick_angle: 0.0,
            dribbler_speed: 0.0,
        }
    }
}

fn motion_to_proto(m: &Motion) -> proto::RobotMoveCommand {
    use proto::robot_move_command::Command as C;
    let c = match *m {
        Motion::Local {
            forward,
            left,
            angular,
        } => C::LocalVelocity(proto::MoveLocalVelocity {
            forward: forward as f32,
            left: left as f32,
            angular: angular as f32,
        }),
        Motion::Global { vel, angular } => C::GlobalVelocity(proto::MoveGlobalVelocity {
            x: vel.x as f32,
            y: vel.y as f32,
            angular: angular as f32,
        }),
        Motion::Wheels(w) => C::WheelVelocity(proto::MoveWheelVelocity {
            front_right: w[0] as f32,
            back_right: w[1] as f32,
            back_left: w[2] as f32,
            front_left: w[3] as f32,
        }),
    };
    proto::RobotMoveCommand { command: Some(c) }
}

/// Encodes robot commands as a simulation-protocol `RobotControl` into `buf` (cleared first).
pub fn encode_robot_control(cmds: &[RobotCmd], buf: &mut Vec<u8>) {
    let msg = proto::RobotControl {
        robot_commands: cmds
            .iter()
            .map(|c| proto::RobotCommand {
                id: c.id,
                move_command: c.motion.as_ref().map(motion_to_proto),
                kick_speed: (c.kick_speed != 0.0).then_some(c.kick_speed as f32),
                kick_angle: (c.kick_angle != 0.0).then_some(c.kick_angle as f32),
                dribbler_speed: (c.dribbler_speed != 0.0).then_some(c.dribbler_speed as f32),
            })
            .collect(),
    };
    buf.clear();
    // Encoding into a Vec cannot run out of capacity.
    let _ = msg.encode(buf);
}

/// Decodes a simulation-protocol `RobotControl` (the simulator's side).
pub fn decode_robot_control(bytes: &[u8]) -> Result<Vec<RobotCmd>, WireError> {
    use proto::robot_move_command::Command as C;
    let m = proto::RobotControl::decode(bytes).map_err(|e| WireError::Malformed(e.to_string()))?;
    let mut out = Vec::with_capacity(m.robot_commands.len());
    for c in &m.robot_commands {
        let motion = match c.move_command.as_ref().and_then(|m| m.command.as_ref()) {
            None => None,
            Some(C::LocalVelocity(l)) => Some(Motion::Local {
                forward: f("forward", l.forward)?,
                left: f("left", l.left)?,
                angular: f("angular", l.angular)?,
            }),
            Some(C::GlobalVelocity(g)) => Some(Motion::Global {
                vel: DVec2::new(f("x", g.x)?, f("y", g.y)?),
                angular: f("angular", g.angular)?,
            }),
            Some(C::WheelVelocity(w)) => Some(Motion::Wheels([
                f("front_right", w.front_right)?,
                f("back_right", w.back_right)?,
                f("back_left", w.back_left)?,
                f("front_left", w.front_left)?,
            ])),
        };
        out.push(RobotCmd {
            id: robot_id(c.id)?,
            motion,
            kick_speed: f("kick_speed", c.kick_speed.unwrap_or(0.0))?,
            kick_angle: f("kick_angle", c.kick_angle.unwrap_or(0.0))?,
            dribbler_speed: f("dribbler_speed", c.dribbler_speed.unwrap_or(0.0))?,
        });
    }
    Ok(out)
}

//! grSim's legacy command packet: per-team robot commands in the robot frame (m/s, rad/s).

use super::{f, robot_id, Motion, RobotCmd, WireError};
use crate::proto;
use prost::Message;
use sslplan_world::{RobotId, Team};

/// One robot's command for grSim's legacy protocol, in the robot frame (m/s, rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GrSimCmd {
    /// Robot id.
    pub id: RobotId,
    /// Forward speed (m/s), grSim's `veltangent`.
    pub forward: f64,
    /// Speed to the left (m/s), grSim's `velnormal`.
    pub left: f64,
    /// Angular velocity (rad/s).
    pub angular: f64,
    /// Flat kick speed (m/s).
    pub kick_speed: f64,
    /// Dribbler on.
    pub spinner: bool,
}

/// Encodes a `grSim_Packet` with commands for one team into `buf` (cleared first).
pub fn encode_grsim_commands(team: Team, timestamp: f64, cmds: &[GrSimCmd], buf: &mut Vec<u8>) {
    let msg = proto::GrSimPacket {
        commands: Some(proto::GrSimCommands {
            timestamp,
            isteamyellow: team == Team::Yellow,
            robot_commands: cmds
                .iter()
                .map(|c| proto::GrSimRobotCommand {
                    id: c.id,
                    kickspeedx: c.kick_speed as f32,
                    kickspeedz: 0.0,
                    veltangent: c.forward as f32,
                    velnormal: c.left as f32,
                    velangular: c.angular as f32,
                    spinner: c.spinner,
                    wheelsspeed: false,
                    wheel1: None,
                    wheel2: None,
                    wheel3: None,
                    wheel4: None,
                })
                .collect(),
        }),
        replacement: None,
    };
    buf.clear();
    let _ = msg.encode(buf);
}

/// Decodes a `grSim_Packet`'s commands: the team and each robot's motion (robot frame).
pub fn decode_grsim_commands(bytes: &[u8]) -> Result<(Team, Vec<RobotCmd>), WireError> {
    let p = proto::GrSimPacket::decode(bytes).map_err(|e| WireError::Malformed(e.to_string()))?;
    let c = p.commands.ok_or(WireError::Empty)?;
    let team = if c.isteamyellow {
        Team::Yellow
    } else {
        Team::Blue
    };
    let mut out = Vec::with_capacity(c.robot_commands.len());
    for r in &c.robot_commands {
        out.push(RobotCmd {
            id: robot_id(r.id)?,
            motion: Some(Motion::Local {
                forward: f("veltangent", r.veltangent)?,
                left: f("velnormal", r.velnormal)?,
                angular: f("velangular", r.velangular)?,
            }),
            kick_speed: f("kickspeedx", r.kickspeedx)?,
            kick_angle: 0.0,
            dribbler_speed: if r.spinner { 1.0 } else { 0.0 },
        });
    }
    Ok((team, out))
}

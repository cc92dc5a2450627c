//! The protocol boundary: decoding the league's messages into SI types (m, s, rad) and
//! encoding our commands. Vision and referee positions are millimetres on the wire; the
//! simulation protocol and grSim commands are metres and m/s already.
//!
//! Every decoder returns a [`WireError`] on malformed, truncated or implausible input and never
//! panics; the caller counts the rejection and goes on.

use sslplan_world::RobotId;

/// Largest robot id the league uses (ids are 0..=15 per team).
pub const MAX_ROBOT_ID: RobotId = 15;
/// Positions further than this from the field center (m) are treated as garbage.
pub const MAX_ABS_COORD: f64 = 100.0;

/// Why a packet was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WireError {
    /// The bytes are not a valid protobuf encoding of the expected message.
    #[error("malformed packet: {0}")]
    Malformed(String),
    /// A value is NaN, infinite or out of any plausible range.
    #[error("implausible value in {field}: {value}")]
    Implausible {
        /// Which field.
        field: &'static str,
        /// The value as decoded (SI units).
        value: f64,
    },
    /// A robot id outside 0..=15.
    #[error("robot id {0} out of range 0..=15")]
    RobotId(u32),
    /// The packet decoded but carries nothing this decoder understands.
    #[error("empty or foreign packet")]
    Empty,
}

fn mm(field: &'static str, v: f32) -> Result<f64, WireError> {
    coord(field, f64::from(v) / 1000.0)
}

fn coord(field: &'static str, v: f64) -> Result<f64, WireError> {
    if v.is_finite() && v.abs() <= MAX_ABS_COORD {
        Ok(v)
    } else {
        Err(WireError::Implausible { field, value: v })
    }
}

fn finite(field: &'static str, v: f64) -> Result<f64, WireError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(WireError::Implausible { field, value: v })
    }
}

fn robot_id(id: u32) -> Result<RobotId, WireError> {
    if id <= MAX_ROBOT_ID {
        Ok(id)
    } else {
        Err(WireError::RobotId(id))
    }
}
fn f(field: &'static str, v: f32) -> Result<f64, WireError> {
    finite(field, f64::from(v))
}

mod grsim;
mod referee;
mod replies;
mod robot_control;
mod sim_control;
mod vision;
pub use grsim::{decode_grsim_commands, encode_grsim_commands, GrSimCmd};
pub use referee::{decode_referee, stage_name, RefCommand, RefereeState};
pub use replies::{decode_grsim_status, decode_robot_control_response, SimReply, MAX_CODE_LEN};
pub use robot_control::{decode_robot_control, encode_robot_control, Motion, RobotCmd};
pub use sim_control::{
    decode_simulator_command, encode_simulator_command, SimControl, TeleportBall, TeleportRobot,
};
pub use vision::{
    decode_vision, geometry_to_proto, BallDetection, DetectionFrame, Geometry, RobotDetection,
    VisionPacket,
};

#[cfg(test)]
mod tests;

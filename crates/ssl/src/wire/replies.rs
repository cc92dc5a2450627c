//! The simulator's answers to our commands: the simulation protocol's
//! `RobotControlResponse` (errors and robot feedback) and grSim's `Robots_Status`.

use super::WireError;
use crate::proto;
use prost::Message;

/// Longest error code kept (bytes); longer codes are cut at a character boundary.
pub const MAX_CODE_LEN: usize = 40;

/// A decoded answer of the simulator.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct SimReply {
    /// Error codes the simulator reported (`"VELOCITY_TYPE"`, `"UNREADABLE"`, ...), cut to
    /// [`MAX_CODE_LEN`] bytes; an error without a code is `"UNKNOWN"`.
    pub errors: Vec<String>,
    /// Robots with feedback (simulation protocol) or status (grSim).
    pub robots: usize,
}

fn code(c: Option<&str>) -> String {
    let c = c.unwrap_or("").trim();
    if c.is_empty() {
        return "UNKNOWN".into();
    }
    let mut end = c.len().min(MAX_CODE_LEN);
    while !c.is_char_boundary(end) {
        end -= 1;
    }
    c[..end].to_string()
}

/// Decodes a simulation-protocol `RobotControlResponse`.
///
/// ```
/// use prost::Message;
/// use sslplan_ssl::{proto, wire::decode_robot_control_response};
/// let bytes = proto::RobotControlResponse {
///     errors: vec![proto::SimulatorError { code: Some("VELOCITY_TYPE".into()), message: None }],
///     feedback: vec![],
/// }
/// .encode_to_vec();
/// assert_eq!(decode_robot_control_response(&bytes)?.errors, ["VELOCITY_TYPE"]);
/// # Ok::<(), sslplan_ssl::wire::WireError>(())
/// ```
pub fn decode_robot_control_response(bytes: &[u8]) -> Result<SimReply, WireError> {
    let r = proto::RobotControlResponse::decode(bytes)
        .map_err(|e| WireError::Malformed(e.to_string()))?;
    Ok(SimReply {
        errors: r.errors.iter().map(|e| code(e.code.as_deref())).collect(),
        robots: r.feedback.len(),
    })
}

/// Decodes grSim's `Robots_Status` (it reports no errors).
pub fn decode_grsim_status(bytes: &[u8]) -> Result<SimReply, WireError> {
    let r = proto::RobotsStatus::decode(bytes).map_err(|e| WireError::Malformed(e.to_string()))?;
    Ok(SimReply {
        errors: Vec::new(),
        robots: r.robots_status.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_missing_long_and_garbage() {
        let long = "É".repeat(30);
        let bytes = proto::RobotControlResponse {
            errors: vec![
                proto::SimulatorError {
                    code: None,
                    message: Some("x".into()),
                },
                proto::SimulatorError {
                    code: Some(long),
                    message: None,
                },
            ],
            feedback: vec![proto::RobotFeedback {
                id: 3,
                dribbler_ball_contact: None,
                custom: None,
            }],
        }
        .encode_to_vec();
        let r = decode_robot_control_response(&bytes).unwrap();
        assert_eq!(r.errors[0], "UNKNOWN");
        assert!(r.errors[1].len() <= MAX_CODE_LEN && r.errors[1].starts_with('É'));
        assert_eq!(r.robots, 1);
        assert!(decode_robot_control_response(&[0xff, 0x01, 0x02]).is_err());
        assert!(decode_grsim_status(&[0x0a, 0xff]).is_err());
    }
}

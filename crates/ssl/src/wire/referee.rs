//! The game controller's `Referee` message: the command in force, the stage, and what
//! the summary and the motion layer need of the rest (millimetres on the wire, SI here).

use super::{mm, WireError};
use crate::proto;
use glam::DVec2;
use prost::Message;

/// The referee commands we act on, plus the rest grouped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RefCommand {
    /// Every robot stops at once.
    Halt,
    /// Robots keep 0.5 m from the ball and drive at most 1.5 m/s.
    Stop,
    /// Anything else (normal start, kick-offs, free kicks, timeouts, ...): play.
    Play(i32),
}

impl RefCommand {
    /// The command's name as the game controller spells it (`"STOP"`,
    /// `"BALL_PLACEMENT_YELLOW"`), `"UNKNOWN"` for a number outside the protocol.
    ///
    /// ```
    /// use sslplan_ssl::wire::RefCommand;
    /// assert_eq!(RefCommand::Halt.name(), "HALT");
    /// assert_eq!(RefCommand::Play(16).name(), "BALL_PLACEMENT_YELLOW");
    /// assert_eq!(RefCommand::Play(99).name(), "UNKNOWN");
    /// ```
    pub fn name(&self) -> &'static str {
        let n = match *self {
            RefCommand::Halt => proto::referee::Command::Halt as i32,
            RefCommand::Stop => proto::referee::Command::Stop as i32,
            RefCommand::Play(n) => n,
        };
        proto::referee::Command::try_from(n).map_or("UNKNOWN", |c| c.as_str_name())
    }
}

/// The name of a referee stage number (`"NORMAL_FIRST_HALF"`), `"UNKNOWN"` outside the protocol.
pub fn stage_name(stage: i32) -> &'static str {
    proto::referee::Stage::try_from(stage).map_or("UNKNOWN", |s| s.as_str_name())
}

/// A decoded referee message (SI).
#[derive(Debug, Clone, PartialEq)]
pub struct RefereeState {
    /// Stage as its wire number (see `proto::referee::Stage`).
    pub stage: i32,
    /// The current command.
    pub command: RefCommand,
    /// Increments with every new command.
    pub command_counter: u32,
    /// Ball placement target (m), if any.
    pub designated_position: Option<DVec2>,
    /// Whether blue defends the positive half, if the game controller says so.
    pub blue_team_on_positive_half: Option<bool>,
    /// Goalkeeper ids (blue, yellow).
    pub goalkeepers: (u32, u32),
    /// Team names (blue, yellow).
    pub names: (String, String),
    /// Scores (blue, yellow).
    pub scores: (u32, u32),
    /// The game controller's `source_identifier`, if it sends one.
    pub source: Option<String>,
}

/// Decodes a game controller `Referee` message.
pub fn decode_referee(bytes: &[u8]) -> Result<RefereeState, WireError> {
    let r = proto::Referee::decode(bytes).map_err(|e| WireError::Malformed(e.to_string()))?;
    if r.packet_timestamp == 0 && r.command_timestamp == 0 {
        return Err(WireError::Empty);
    }
    let command = match proto::referee::Command::try_from(r.command) {
        Ok(proto::referee::Command::Halt) => RefCommand::Halt,
        Ok(proto::referee::Command::Stop) => RefCommand::Stop,
        Ok(c) => RefCommand::Play(c as i32),
        Err(_) => {
            return Err(WireError::Implausible {
                field: "referee.command",
                value: f64::from(r.command),
            })
        }
    };
    let designated_position = match &r.designated_position {
        Some(p) => Some(DVec2::new(
            mm("designated_position.x", p.x)?,
            mm("designated_position.y", p.y)?,
        )),
        None => None,
    };
    Ok(RefereeState {
        stage: r.stage,
        command,
        command_counter: r.command_counter,
        designated_position,
        blue_team_on_positive_half: r.blue_team_on_positive_half,
        goalkeepers: (r.blue.goalkeeper, r.yellow.goalkeeper),
        names: (r.blue.name.clone(), r.yellow.name.clone()),
        scores: (r.blue.score, r.yellow.score),
        source: r.source_identifier.clone(),
    })
}

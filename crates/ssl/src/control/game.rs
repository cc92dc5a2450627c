//! The referee's command and stage as the team planner's game state
//! ([`sslplan_world::GameState`]): which command means which motion constraints, and when a
//! restart's constraints end (the ball moved [`BALL_MOVED_DISTANCE`] since the command).

use crate::wire::{RefCommand, RefereeState};
use glam::DVec2;
use sslplan_world::rules::BALL_MOVED_DISTANCE;
use sslplan_world::{GameState, RobotId, Team};

/// Referee command numbers (`proto::referee::Command`).
mod cmd {
    pub const NORMAL_START: i32 = 2;
    pub const PREPARE_KICKOFF_YELLOW: i32 = 4;
    pub const PREPARE_KICKOFF_BLUE: i32 = 5;
    pub const PREPARE_PENALTY_YELLOW: i32 = 6;
    pub const PREPARE_PENALTY_BLUE: i32 = 7;
    pub const DIRECT_FREE_YELLOW: i32 = 8;
    pub const INDIRECT_FREE_BLUE: i32 = 11;
    pub const TIMEOUT_YELLOW: i32 = 12;
    pub const TIMEOUT_BLUE: i32 = 13;
    pub const GOAL_YELLOW: i32 = 14;
    pub const GOAL_BLUE: i32 = 15;
    pub const BALL_PLACEMENT_YELLOW: i32 = 16;
    pub const BALL_PLACEMENT_BLUE: i32 = 17;
}

/// Stages without play (`proto::referee::Stage`): half time, the breaks, the game's end.
const BREAK_STAGES: [i32; 5] = [2, 5, 8, 11, 13];

/// What the controller knows of the referee beyond the current command, and the restart
/// in progress.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RefereeContext {
    /// The last decoded referee message, if any.
    last: Option<RefereeState>,
    /// The command of the previous cycle.
    previous: Option<RefCommand>,
    /// The last PREPARE command before the current NORMAL_START, if any.
    prepared: Option<i32>,
    /// Where the ball was when the current restart began; `None` once it moved.
    restart_ball: Option<Option<DVec2>>,
}

fn team_of(yellow: bool) -> Team {
    if yellow {
        Team::Yellow
    } else {
        Team::Blue
    }
}

/// The state of a NORMAL_START after PREPARE command `p`.
fn restart_of(p: i32) -> GameState {
    match p {
        cmd::PREPARE_KICKOFF_YELLOW | cmd::PREPARE_KICKOFF_BLUE => GameState::Kickoff {
            by: team_of(p == cmd::PREPARE_KICKOFF_YELLOW),
        },
        _ => GameState::Penalty {
            by: team_of(p == cmd::PREPARE_PENALTY_YELLOW),
        },
    }
}

impl RefereeContext {
    /// Takes in a decoded referee message (its designated position, side, goalkeepers and
    /// stage count from now on).
    pub fn update(&mut self, state: &RefereeState) {
        self.last = Some(state.clone());
    }

    /// Whether blue defends the positive half (default false without a referee message).
    pub fn blue_on_positive_half(&self) -> bool {
        self.last
            .as_ref()
            .and_then(|s| s.blue_team_on_positive_half)
            .unwrap_or(false)
    }

    /// The goalkeeper id of `team`, if a referee message named one.
    pub fn goalkeeper(&self, team: Team) -> Option<RobotId> {
        self.last.as_ref().map(|s| match team {
            Team::Blue => s.goalkeepers.0,
            Team::Yellow => s.goalkeepers.1,
        })
    }

    /// The game state of `command` this cycle, with the ball seen at `ball` (m). Without a
    /// referee message, only HALT and STOP constrain (as before the game states).
    pub fn game_state(&mut self, command: RefCommand, ball: Option<DVec2>) -> GameState {
        let changed = self.previous != Some(command);
        self.previous = Some(command);
        if changed {
            if let RefCommand::Play(c) = command {
                if (cmd::PREPARE_KICKOFF_YELLOW..=cmd::PREPARE_PENALTY_BLUE).contains(&c) {
                    self.prepared = Some(c);
                } else if c != cmd::NORMAL_START {
                    self.prepared = None;
                }
            } else if command != RefCommand::Halt {
                self.prepared = None;
            }
            self.restart_ball = Some(ball);
        }
        let Some((stage, designated)) =
            self.last.as_ref().map(|s| (s.stage, s.designated_position))
        else {
            return match command {
                RefCommand::Halt => GameState::Halt,
                RefCommand::Stop => GameState::Stop,
                RefCommand::Play(_) => GameState::Play,
            };
        };
        let prepared = self.prepared;
        let c = match command {
            RefCommand::Halt => return GameState::Halt,
            _ if BREAK_STAGES.contains(&stage) => return GameState::Stopped,
            RefCommand::Stop => return GameState::Stop,
            RefCommand::Play(c) => c,
        };
        match c {
            cmd::PREPARE_KICKOFF_YELLOW | cmd::PREPARE_KICKOFF_BLUE => GameState::Kickoff {
                by: team_of(c == cmd::PREPARE_KICKOFF_YELLOW),
            },
            cmd::PREPARE_PENALTY_YELLOW | cmd::PREPARE_PENALTY_BLUE => GameState::Penalty {
                by: team_of(c == cmd::PREPARE_PENALTY_YELLOW),
            },
            cmd::NORMAL_START => match prepared {
                Some(p) if self.ball_still(ball) => restart_of(p),
                _ => GameState::Play,
            },
            cmd::DIRECT_FREE_YELLOW..=cmd::INDIRECT_FREE_BLUE if self.ball_still(ball) => {
                GameState::FreeKick {
                    by: team_of(c % 2 == 0),
                }
            }
            cmd::TIMEOUT_YELLOW | cmd::TIMEOUT_BLUE => GameState::Stopped,
            cmd::GOAL_YELLOW | cmd::GOAL_BLUE => GameState::Stop,
            cmd::BALL_PLACEMENT_YELLOW | cmd::BALL_PLACEMENT_BLUE => match designated {
                Some(target) => GameState::BallPlacement {
                    by: team_of(c == cmd::BALL_PLACEMENT_YELLOW),
                    target,
                },
                None => GameState::Stop,
            },
            _ => GameState::Play,
        }
    }

    /// Whether the ball has not moved [`BALL_MOVED_DISTANCE`] since the command began
    /// (sticky: once moved, the restart is over). A ball not seen at the start counts from
    /// where it is first seen.
    fn ball_still(&mut self, ball: Option<DVec2>) -> bool {
        match (self.restart_ball, ball) {
            (None, _) => false,
            (Some(None), b) => {
                self.restart_ball = Some(b);
                true
            }
            (Some(Some(_)), None) => true,
            (Some(Some(b0)), Some(b)) => {
                let still = (b - b0).length() < BALL_MOVED_DISTANCE;
                if !still {
                    self.restart_ball = None;
                }
                still
            }
        }
    }
}

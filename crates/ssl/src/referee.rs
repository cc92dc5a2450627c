//! Which referee command is in force: start-up, silence and sources.
//!
//! With a referee configured, nothing moves until the first valid packet (HALT is the
//! start-up state). After [`RefereeConfig::silence`] without a packet of the followed source
//! the robots fall back to STOP. The first `source_identifier` seen is followed (or the one
//! configured); packets of other sources are counted, not obeyed. Without a referee
//! ([`RefereeWatch::free_play`]) the robots play freely.
//!
//! Pure logic on an injected clock (s); [`crate::runner`] feeds it from the network.
//!
//! ```
//! use sslplan_ssl::referee::{RefereeConfig, RefereeWatch, Reason};
//! use sslplan_ssl::wire::RefCommand;
//! let mut r = RefereeWatch::new(RefereeConfig::default());
//! assert_eq!(r.mode(0.0), (RefCommand::Halt, Reason::WaitingForReferee));
//! ```

use crate::wire::{decode_referee, stage_name, RefCommand, WireError};
use std::collections::{BTreeMap, VecDeque};

/// Settings of the referee watch.
#[derive(Debug, Clone, PartialEq)]
pub struct RefereeConfig {
    /// Without a packet of the followed source for this long, STOP is in force (s), default 1.
    pub silence: f64,
    /// Follow only this `source_identifier`; `None`: the first one seen.
    pub source: Option<String>,
}

impl Default for RefereeConfig {
    fn default() -> Self {
        RefereeConfig {
            silence: 1.0,
            source: None,
        }
    }
}

/// Why the command in force is what it is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Reason {
    /// No referee configured: free play.
    NoReferee,
    /// No valid packet yet: HALT.
    WaitingForReferee,
    /// The followed source fell silent: STOP.
    RefereeSilent,
    /// The referee's own command.
    Referee,
}

impl Reason {
    /// A short explanation for the status line, empty for the referee's own command.
    pub fn explain(&self) -> &'static str {
        match self {
            Reason::NoReferee => "no referee",
            Reason::WaitingForReferee => "waiting for the first referee packet",
            Reason::RefereeSilent => "referee silent",
            Reason::Referee => "",
        }
    }
}

/// The name shown for `cmd` in force for `reason`: the command's name, `"FREE_PLAY"`
/// without a referee.
pub fn display_name(cmd: RefCommand, reason: Reason) -> &'static str {
    match reason {
        Reason::NoReferee => "FREE_PLAY",
        _ => cmd.name(),
    }
}

/// One entry of the referee timeline.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TimelineEntry {
    /// Command name (`"STOP"`), or the fallback's name with its reason.
    pub command: &'static str,
    /// Stage name (`"NORMAL_FIRST_HALF"`), empty for a fallback.
    pub stage: &'static str,
    /// Why this command was in force.
    pub reason: Reason,
    /// Time entered (s since the start of the run).
    pub t_s: f64,
}

/// Longest timeline kept; older entries are dropped (and counted).
pub const MAX_TIMELINE: usize = 256;
/// Most sources counted by name; further ones are counted together as `"(others)"`.
pub const MAX_SOURCES: usize = 8;

/// What the summary says about the referee.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RefereeSummary {
    /// The source followed (`""` for packets without an identifier), `None` if none yet.
    pub followed_source: Option<String>,
    /// Valid packets per source identifier.
    pub packets_by_source: BTreeMap<String, u64>,
    /// Valid packets of other sources (not obeyed).
    pub ignored_packets: u64,
    /// Packets that did not decode.
    pub rejected_packets: u64,
    /// Packets of the followed source per command name.
    pub packets_by_command: BTreeMap<&'static str, u64>,
    /// Times the silence fallback (STOP) began.
    pub silence_fallbacks: u64,
    /// Commands in force over the run (the last [`MAX_TIMELINE`]).
    pub timeline: Vec<TimelineEntry>,
    /// Timeline entries dropped from the front.
    pub timeline_dropped: u64,
}

/// The referee state of a run.
#[derive(Debug, Clone)]
pub struct RefereeWatch {
    cfg: RefereeConfig,
    free: bool,
    followed: Option<String>,
    last: Option<(RefCommand, i32, f64)>,
    by_source: BTreeMap<String, u64>,
    by_command: BTreeMap<&'static str, u64>,
    ignored: u64,
    rejected: u64,
    fallbacks: u64,
    timeline: VecDeque<TimelineEntry>,
    dropped: u64,
    in_force: Option<(RefCommand, Reason, i32)>,
}

impl RefereeWatch {
    /// A watch waiting for its first packet (HALT until then).
    pub fn new(cfg: RefereeConfig) -> Self {
        RefereeWatch {
            followed: cfg.source.clone(),
            cfg,
            free: false,
            last: None,
            by_source: BTreeMap::new(),
            by_command: BTreeMap::new(),
            ignored: 0,
            rejected: 0,
            fallbacks: 0,
            timeline: VecDeque::new(),
            dropped: 0,
            in_force: None,
        }
    }

    /// No referee: free play throughout.
    pub fn free_play() -> Self {
        RefereeWatch {
            free: true,
            ..Self::new(RefereeConfig::default())
        }
    }

    /// Takes one referee datagram that arrived at `now` (s).
    pub fn on_packet(&mut self, bytes: &[u8], now: f64) -> Result<(), WireError> {
        let s = decode_referee(bytes).inspect_err(|_| self.rejected += 1)?;
        let source = s.source.unwrap_or_default();
        let known = self.by_source.contains_key(&source) || self.by_source.len() < MAX_SOURCES;
        let key = if known {
            source.clone()
        } else {
            "(others)".into()
        };
        *self.by_source.entry(key).or_insert(0) += 1;
        let followed = self.followed.get_or_insert_with(|| source.clone());
        if *followed != source {
            self.ignored += 1;
            return Ok(());
        }
        *self.by_command.entry(s.command.name()).or_insert(0) += 1;
        self.last = Some((s.command, s.stage, now));
        self.mode(now);
        Ok(())
    }

    /// The command in force at `now` (s) and why; records changes in the timeline.
    pub fn mode(&mut self, now: f64) -> (RefCommand, Reason) {
        let (cmd, reason, stage) = match self.last {
            _ if self.free => (RefCommand::Play(-1), Reason::NoReferee, -1),
            None => (RefCommand::Halt, Reason::WaitingForReferee, -1),
            Some((_, _, t)) if now - t > self.cfg.silence => {
                (RefCommand::Stop, Reason::RefereeSilent, -1)
            }
            Some((c, stage, _)) => (c, Reason::Referee, stage),
        };
        if self.in_force != Some((cmd, reason, stage)) {
            if reason == Reason::RefereeSilent {
                self.fallbacks += 1;
            }
            self.in_force = Some((cmd, reason, stage));
            if self.timeline.len() == MAX_TIMELINE {
                self.timeline.pop_front();
                self.dropped += 1;
            }
            self.timeline.push_back(TimelineEntry {
                command: display_name(cmd, reason),
                stage: if stage < 0 { "" } else { stage_name(stage) },
                reason,
                t_s: now,
            });
        }
        (cmd, reason)
    }

    /// Valid packets of the followed source.
    pub fn followed_packets(&self) -> u64 {
        self.by_command.values().sum()
    }

    /// What the summary says.
    pub fn summary(&self) -> RefereeSummary {
        RefereeSummary {
            followed_source: self.followed.clone().filter(|_| self.last.is_some()),
            packets_by_source: self.by_source.clone(),
            ignored_packets: self.ignored,
            rejected_packets: self.rejected,
            packets_by_command: self.by_command.clone(),
            silence_fallbacks: self.fallbacks,
            timeline: self.timeline.iter().cloned().collect(),
            timeline_dropped: self.dropped,
        }
    }
}

#[cfg(test)]
mod tests;

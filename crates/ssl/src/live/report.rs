//! What the loop reports: the status line about twice a second and the summary at the end.

use super::Live;
use crate::control::ControlStats;
use crate::filter::FilterStats;
use crate::referee::{Reason, RefereeSummary};
use crate::runner::Protocol;
use crate::stats::{Histogram, Quantiles};
use crate::vclock::ClockStats;
use sslplan_world::{RobotId, Team};
use std::collections::BTreeMap;

/// Counters of the loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub struct Counters {
    /// Vision datagrams received.
    pub vision_packets: u64,
    /// Vision datagrams that did not decode (counted, ignored).
    pub vision_rejected: u64,
    /// Referee datagrams received (valid or not, any source).
    pub referee_packets: u64,
    /// Answers of the simulator to our commands.
    pub sim_replies: u64,
    /// Answers that did not decode.
    pub sim_replies_rejected: u64,
    /// Cycles started by a detection frame.
    pub vision_cycles: u64,
    /// Cycles started by the timer (no new frame a period and a quarter after the last cycle).
    pub timer_cycles: u64,
    /// Cycles whose commands left more than a period after their trigger (the frame's
    /// arrival or the timer's deadline): our own processing was late.
    pub deadline_misses: u64,
    /// Cycles with every robot braked because vision was missing or every track was lost.
    pub vision_timeout_cycles: u64,
    /// Cycles under HALT (the referee's, or waiting for the first referee packet).
    pub halt_cycles: u64,
    /// Command packets that could not be sent.
    pub send_errors: u64,
}

/// Timing of the loop (ms quantiles).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Timing {
    /// What the loop followed: `"vision"` when at least 90% of the vision source's capture
    /// times started their own cycle, else `"timer"` (vision missing, or too fast for us).
    pub paced_by: &'static str,
    /// The vision source listened to (address and interface).
    pub vision_source: String,
    /// Nominal loop period (ms); the timer runs a period and a quarter after the last cycle.
    pub nominal_period_ms: f64,
    /// Time between cycle starts.
    pub loop_period: Quantiles,
    /// The vision source's frame period: time between consecutive capture times.
    pub frame_period: Quantiles,
    /// |time between two frame-started cycles - time between their frames' capture times|:
    /// how closely the loop follows the vision source.
    pub loop_jitter: Quantiles,
    /// From the arrival of a frame's first packet to its cycle's commands sent.
    pub latency: Quantiles,
    /// From the arrival of a frame's first packet to the start of its cycle: the wait for
    /// the frame's other cameras (at most the merge wait) plus any delay in being scheduled.
    pub frame_wait: Quantiles,
    /// Cycle start to all commands sent (filter prediction, obstacles, planning of every
    /// robot, encoding, sending).
    pub cycle_time: Quantiles,
    /// How late timer cycles started after their deadline: the achieved "at the latest"
    /// figure is the nominal period x 1.25 plus this.
    pub timer_lateness: Quantiles,
}

/// Where the `rows` demo sent the team ([`crate::control::rows_x`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RowsChoice {
    /// The team's centroid x when the rows were chosen (m).
    pub centroid_x: f64,
    /// The row's x (m): on the far side of the center line from the centroid.
    pub x: f64,
    /// Robots placed.
    pub robots: usize,
}

/// What `run` reports at the end (`--json`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RunSummary {
    /// Team.
    pub team: Team,
    /// Protocol used.
    pub protocol: Protocol,
    /// Run time (s).
    pub duration_s: f64,
    /// Robots we drove.
    pub robots_controlled: usize,
    /// Of those, at their target (within the controller's arrive distance and speed) in at
    /// least half of the cycles of the run's last second ([`super::AT_TARGET_WINDOW`]).
    pub targets_reached: usize,
    /// Ids not at their target in that sense.
    pub not_reached: Vec<RobotId>,
    /// How each robot ended: final position, distance to its target, position spread over
    /// the last 5 s from the filter and from the raw detections ([`super::settle`]).
    pub per_robot: Vec<super::settle::RobotEnd>,
    /// With `--targets rows`: where the team was sent.
    pub rows: Option<RowsChoice>,
    /// Robot-robot contacts seen in the filtered world (pairs closer than two radii).
    pub contacts: u64,
    /// Of those, with relative speed above 1.5 m/s (bot crashes).
    pub bot_crashes: u64,
    /// Timing.
    #[serde(flatten)]
    pub timing: Timing,
    /// Counters.
    #[serde(flatten)]
    pub counters: Counters,
    /// Cycles run.
    pub cycles: u64,
    /// Errors the simulator reported, by code.
    pub sim_errors: BTreeMap<String, u64>,
    /// No usable detection frame within the vision grace (2 s): see `warnings`.
    pub vision_missing: bool,
    /// Warnings (for example no vision in the first seconds).
    pub warnings: Vec<String>,
    /// Referee: sources, commands, timeline.
    pub referee: RefereeSummary,
    /// Camera clocks: implausible capture times, clock jumps.
    pub clocks: ClockStats,
    /// Vision filter counters.
    pub filter: FilterStats,
    /// Controller counters.
    pub control: ControlStats,
    /// Frames handed to a viewer (`run --view`) and dropped because it was behind.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub view_frames: Option<ViewFrames>,
    /// How the loop's thread was scheduled (`"SCHED_FIFO 10"` with `run --realtime 10`
    /// where permitted, else `"normal, nice 0"`); set by the runner.
    pub scheduling: String,
}

/// What the viewer's tap did over a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct ViewFrames {
    /// Frames handed to the viewer.
    pub sent: u64,
    /// Frames dropped because the viewer was behind.
    pub dropped: u64,
}

/// A live status line.
#[derive(Debug, Clone, PartialEq)]
pub struct Status {
    /// Vision packets per second over the last interval.
    pub vision_rate: f64,
    /// Robots seen (both teams).
    pub robots_seen: usize,
    /// Our robots at their target now.
    pub reached: usize,
    /// Robots we drive.
    pub controlled: usize,
    /// Mean cycle time over the last interval (ms): cycle start to commands sent.
    pub loop_ms: f64,
    /// Longest cycle time over the last interval (ms).
    pub loop_max_ms: f64,
    /// The referee command in force (`"STOP"`, `"BALL_PLACEMENT_YELLOW"`; `"FREE_PLAY"`
    /// without a referee).
    pub referee: &'static str,
    /// Why that command is in force.
    pub reason: Reason,
    /// Whether every robot is braked for missing vision.
    pub vision_lost: bool,
    /// Simulator errors over the last interval.
    pub sim_errors: u64,
    /// The most frequent simulator error code so far.
    pub sim_error_code: Option<String>,
    /// With `--targets rows`, once chosen: where the team was sent.
    pub rows: Option<RowsChoice>,
}

/// The distributions of a run.
#[derive(Debug, Clone, Default)]
pub(super) struct Hists {
    pub loop_period: Histogram,
    pub frame_period: Histogram,
    pub loop_jitter: Histogram,
    pub latency: Histogram,
    pub frame_wait: Histogram,
    pub cycle_time: Histogram,
    pub timer_lateness: Histogram,
}

/// Since the last status line.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Interval {
    pub since: f64,
    pub vision: u64,
    pub sim_errors: u64,
    cycles: u64,
    busy_sum: f64,
    busy_max: f64,
}

impl Interval {
    pub fn cycle(&mut self, busy: f64) {
        self.cycles += 1;
        self.busy_sum += busy;
        self.busy_max = self.busy_max.max(busy);
    }
}

impl Live {
    /// The status line at `now` (s); starts a new interval.
    pub fn status(&mut self, now: f64) -> Status {
        let i = self.interval;
        let dt = (now - i.since).max(1e-9);
        let reached = self
            .controller
            .targets()
            .keys()
            .filter(|&&id| self.controller.arrived(&self.world, id))
            .count();
        self.interval = super::Interval {
            since: now,
            ..Default::default()
        };
        Status {
            vision_rate: i.vision as f64 / dt,
            robots_seen: self.world.robots.len(),
            reached,
            controlled: self.controller.targets().len(),
            loop_ms: if i.cycles == 0 {
                0.0
            } else {
                1000.0 * i.busy_sum / i.cycles as f64
            },
            loop_max_ms: 1000.0 * i.busy_max,
            referee: crate::referee::display_name(self.mode.0, self.mode.1),
            reason: self.mode.1,
            vision_lost: self.lost,
            sim_errors: i.sim_errors,
            sim_error_code: self
                .sim_errors
                .iter()
                .max_by_key(|(_, &n)| n)
                .map(|(c, _)| c.clone()),
            rows: self.rows,
        }
    }

    /// The summary at `now` (s).
    pub fn summary(&self, now: f64) -> RunSummary {
        let (reached, not_reached) = self.at_target(now);
        let c = self.counters;
        // New capture times seen.
        let frames = self.hists.frame_period.count() + u64::from(self.newest_t.is_some());
        RunSummary {
            team: self.team,
            protocol: self.protocol,
            duration_s: now,
            robots_controlled: self.controller.targets().len(),
            targets_reached: reached,
            not_reached,
            per_robot: self.settle.ends(self.controller.targets(), now),
            rows: self.rows,
            contacts: self.contacts.contacts,
            bot_crashes: self.contacts.crashes,
            timing: Timing {
                paced_by: if frames > 0 && c.vision_cycles * 10 >= frames * 9 {
                    "vision"
                } else {
                    "timer"
                },
                vision_source: self.vision_addr.clone(),
                nominal_period_ms: self.period * 1000.0,
                loop_period: self.hists.loop_period.quantiles(),
                frame_period: self.hists.frame_period.quantiles(),
                loop_jitter: self.hists.loop_jitter.quantiles(),
                latency: self.hists.latency.quantiles(),
                frame_wait: self.hists.frame_wait.quantiles(),
                cycle_time: self.hists.cycle_time.quantiles(),
                timer_lateness: self.hists.timer_lateness.quantiles(),
            },
            counters: c,
            cycles: self.controller.stats().cycles,
            sim_errors: self.sim_errors.clone(),
            vision_missing: self.vision_missing,
            warnings: self.warnings.clone(),
            referee: self.referee.summary(),
            clocks: self.clocks.stats(),
            filter: self.filter.stats(),
            control: self.controller.stats(),
            view_frames: self.tap.as_ref().map(|t| ViewFrames {
                sent: t.sent(),
                dropped: t.dropped(),
            }),
            scheduling: String::new(),
        }
    }
}

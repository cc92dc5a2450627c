//! The live loop's logic, without sockets or clocks: datagrams go in with their arrival
//! time, the loop says when it must run next, and a cycle gives the robot commands. Driven
//! by [`crate::runner`] on the network and by tests on an injected clock.
//!
//! Times are seconds on the local clock since the start of the run. Camera capture times are
//! mapped onto that clock ([`crate::vclock`]), so the filter, the planner and the referee share
//! one time base whatever the cameras' clocks do.
//!
//! Latency: the clocks place a frame at its arrival up to a constant, the vision latency
//! ([`crate::filter::FilterParams::vision_delay`]), which is subtracted, so the filter works
//! in capture time. The team planner gets the world predicted to when the cycle's commands
//! take effect ([`crate::control::ControlParams::command_delay`]): our robots by the
//! commands already sent, the others at constant velocity ([`crate::control::predict`]).
//!
//! Timing: a cycle runs as soon as a detection frame of a new capture time arrives (after the
//! other active cameras of that capture time, waiting at most [`RunConfig::merge_wait`]), and
//! at the latest one period and a quarter after the previous cycle, on the filter's
//! prediction, so commands are streamed at least at the loop rate when vision is slower or
//! missing.
//!
//! ```
//! use sslplan_ssl::live::Live;
//! use sslplan_ssl::runner::RunConfig;
//! use sslplan_world::Team;
//! let mut live = Live::new(&RunConfig::new(Team::Blue));
//! // Nothing arrived: the first cycle is due at once, the next one a period and a quarter later.
//! assert!(live.due(0.0));
//! live.cycle(0.0);
//! live.after_send(0.0001, true);
//! assert!((live.wake_at() - 0.0125).abs() < 1e-12);
//! ```

use crate::contacts::ContactWatch;
use crate::control::{rows_targets, rows_x, Controller, Override};
use crate::filter::{VisionFilter, WorldState};
use crate::referee::{Reason, RefereeConfig, RefereeWatch};
use crate::runner::{Protocol, RunConfig, Targets};
use crate::vclock::CameraClocks;
use crate::wire::{
    decode_grsim_status, decode_robot_control_response, decode_vision, Motion, RefCommand, RobotCmd,
};
use glam::DVec2;
use sslplan_world::{Field, RobotId, Team};
use std::collections::{BTreeMap, VecDeque};

mod report;
pub mod settle;
pub mod tap;
pub use report::{Counters, RowsChoice, RunSummary, Status, Timing, ViewFrames};
use report::{Hists, Interval};

/// Frames whose local capture times are this close (s) belong to one capture time.
pub const SAME_FRAME: f64 = 0.001;
/// Window (s) in which a camera counts as active for merging.
const ACTIVE_WINDOW: f64 = 0.5;
/// Window (s) over which "at target" is judged at the end of the run.
pub const AT_TARGET_WINDOW: f64 = 1.0;
/// Cycles remembered for the at-target judgement.
const ARRIVAL_CYCLES: usize = 1024;
/// Distinct simulator error codes counted by name; others count as `"(others)"`.
pub const MAX_ERROR_CODES: usize = 16;

/// What started a cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Trigger {
    /// A detection frame of capture time `t` whose first packet arrived at `arrival`.
    Frame { arrival: f64, t: f64 },
    /// No frame: the timer, due at `deadline`.
    Timer { deadline: f64 },
}

impl Trigger {
    fn time(&self) -> f64 {
        match *self {
            Trigger::Frame { arrival, .. } => arrival,
            Trigger::Timer { deadline } => deadline,
        }
    }
}

/// A frame waiting for its other cameras.
#[derive(Debug, Clone, Copy)]
struct Pending {
    arrival: f64,
    t: f64,
    cams: usize,
}

/// The loop of one team: filter, camera clocks, referee, controller and statistics.
#[derive(Debug)]
pub struct Live {
    team: Team,
    protocol: Protocol,
    period: f64,
    merge_wait: f64,
    watchdog: f64,
    vision_timeout: f64,
    vision_grace: f64,
    vision_addr: String,
    filter: VisionFilter,
    vision_delay: f64,
    clocks: CameraClocks,
    referee: RefereeWatch,
    controller: Controller,
    field: Field,
    rows_pending: bool,
    rows: Option<report::RowsChoice>,
    world: WorldState,
    filtered: WorldState,
    cmds: Vec<RobotCmd>,
    contacts: ContactWatch,
    pending: Option<Pending>,
    cycled_t: f64,
    newest_t: Option<f64>,
    last_frame: Option<f64>,
    last_start: Option<f64>,
    prev_frame_cycle: Option<(f64, f64)>,
    current: Option<(f64, Trigger)>,
    arrivals: VecDeque<(f64, u16)>,
    counters: Counters,
    hists: Hists,
    interval: Interval,
    sim_errors: BTreeMap<String, u64>,
    warnings: Vec<String>,
    mode: (RefCommand, Reason),
    lost: bool,
    checked_vision: bool,
    vision_missing: bool,
    /// The viewer's tap, if one watches ([`Live::set_tap`]).
    tap: Option<tap::FrameTap>,
    /// The last cycle stopped every robot instead of planning.
    stopped: bool,
    /// Our robots' positions over the end of the run (the summary's `per_robot`).
    settle: settle::SettleWatch,
}

/// The centroid of `team`'s robots in `world` (m), if any is seen.
fn centroid(world: &WorldState, team: Team) -> Option<DVec2> {
    let (sum, n) = world
        .robots
        .iter()
        .filter(|r| r.team == team)
        .fold((DVec2::ZERO, 0u32), |(s, n), r| (s + r.pos, n + 1));
    (n > 0).then(|| sum / f64::from(n))
}

impl Live {
    /// The loop for `cfg` at time 0.
    pub fn new(cfg: &RunConfig) -> Self {
        let field = Field::DIVISION_A;
        let initial = match &cfg.targets {
            Targets::Map(m) => m.clone(),
            Targets::Rows => BTreeMap::new(),
        };
        let referee = match cfg.referee {
            Some(_) => RefereeWatch::new(RefereeConfig {
                silence: cfg.referee_silence,
                source: cfg.referee_source.clone(),
            }),
            None => RefereeWatch::free_play(),
        };
        Live {
            team: cfg.team,
            protocol: cfg.protocol,
            period: cfg.period,
            merge_wait: cfg.merge_wait.clamp(0.0, cfg.period / 2.0),
            // A period plus a grace, so that a frame arriving slightly late still triggers its
            // own cycle instead of being caught up by a prediction cycle just before it.
            watchdog: cfg.period * 1.25,
            vision_timeout: cfg.vision_timeout,
            vision_grace: cfg.vision_grace,
            vision_addr: format!("{} on interface {}", cfg.vision, cfg.iface),
            filter: VisionFilter::new(cfg.filter),
            vision_delay: if cfg.filter.vision_delay.is_finite() {
                cfg.filter.vision_delay.clamp(0.0, 0.5)
            } else {
                0.0
            },
            clocks: CameraClocks::default(),
            referee,
            controller: Controller::new(cfg.team, field, cfg.control, initial),
            field,
            rows_pending: cfg.targets == Targets::Rows,
            rows: None,
            world: WorldState::default(),
            filtered: WorldState::default(),
            cmds: Vec::with_capacity(16),
            contacts: ContactWatch::default(),
            pending: None,
            cycled_t: f64::NEG_INFINITY,
            newest_t: None,
            last_frame: None,
            last_start: None,
            prev_frame_cycle: None,
            current: None,
            arrivals: VecDeque::with_capacity(ARRIVAL_CYCLES),
            counters: Counters::default(),
            hists: Hists::default(),
            interval: Interval::default(),
            sim_errors: BTreeMap::new(),
            warnings: Vec::new(),
            mode: (RefCommand::Halt, Reason::WaitingForReferee),
            lost: true,
            checked_vision: false,
            vision_missing: false,
            tap: None,
            stopped: true,
            settle: settle::SettleWatch::default(),
        }
    }

    /// Hands every cycle's frame to a viewer through `tap`, after the cycle's commands are
    /// sent ([`Live::after_send`]); the loop never waits for it.
    pub fn set_tap(&mut self, tap: tap::FrameTap) {
        self.tap = Some(tap);
    }

    /// The viewer's tap, if any (its counters).
    pub fn tap(&self) -> Option<&tap::FrameTap> {
        self.tap.as_ref()
    }

    /// Takes one vision datagram that arrived at `now` (s).
    pub fn on_vision(&mut self, bytes: &[u8], now: f64) {
        self.counters.vision_packets += 1;
        self.interval.vision += 1;
        let Ok(p) = decode_vision(bytes) else {
            self.counters.vision_rejected += 1;
            return;
        };
        if let Some(g) = p.geometry {
            if g.field != self.field {
                self.field = g.field;
                self.controller.set_field(g.field);
            }
        }
        let Some(mut d) = p.detection else {
            return;
        };
        let Some(t) = self.clocks.map(d.camera_id, d.t_capture, now) else {
            return;
        };
        // Capture time on the local clock: the mapped time less the latency it hides.
        d.t_capture = t - self.vision_delay;
        let targets = self.controller.targets();
        for r in d.robots.iter().filter(|r| r.team == self.team) {
            if targets.contains_key(&r.id) {
                self.settle.detection(r.id, d.camera_id, now, r.pos);
            }
        }
        self.filter.add_frame(&d);
        self.last_frame = Some(now);
        if self.newest_t.is_none_or(|n| t > n + SAME_FRAME) {
            if let Some(n) = self.newest_t {
                self.hists.frame_period.record(t - n);
            }
            self.newest_t = Some(t);
        }
        // A new capture time triggers a cycle; late cameras of a frame already used only
        // update the filter.
        if t <= self.cycled_t + SAME_FRAME {
            return;
        }
        match &mut self.pending {
            Some(p) if (p.t - t).abs() <= SAME_FRAME => p.cams += 1,
            Some(p) if t < p.t => {}
            _ => {
                let arrival = self.pending.map_or(now, |p| p.arrival);
                self.pending = Some(Pending {
                    arrival,
                    t,
                    cams: 1,
                });
            }
        }
    }

    /// Takes one referee datagram that arrived at `now` (s).
    pub fn on_referee(&mut self, bytes: &[u8], now: f64) {
        self.counters.referee_packets += 1;
        if self.referee.on_packet(bytes, now).is_ok() {
            if let Some(state) = self.referee.last_state() {
                self.controller.set_referee(state);
            }
        }
    }

    /// Takes one answer of the simulator to our commands.
    pub fn on_sim_reply(&mut self, bytes: &[u8]) {
        self.counters.sim_replies += 1;
        let reply = match self.protocol {
            Protocol::SslSim => decode_robot_control_response(bytes),
            Protocol::GrSim => decode_grsim_status(bytes),
        };
        let Ok(reply) = reply else {
            self.counters.sim_replies_rejected += 1;
            return;
        };
        for code in reply.errors {
            let known = self.sim_errors.contains_key(&code);
            let key = if known || self.sim_errors.len() < MAX_ERROR_CODES {
                code
            } else {
                "(others)".to_string()
            };
            *self.sim_errors.entry(key).or_insert(0) += 1;
            self.interval.sim_errors += 1;
        }
    }

    fn timer_deadline(&self) -> f64 {
        self.last_start.map_or(0.0, |s| s + self.watchdog)
    }

    fn frame_ready(&self, now: f64) -> bool {
        self.pending.is_some_and(|p| {
            p.cams >= self.clocks.active(now, ACTIVE_WINDOW) || now >= p.arrival + self.merge_wait
        })
    }

    /// Whether a cycle is due at `now` (s).
    pub fn due(&self, now: f64) -> bool {
        self.frame_ready(now) || now >= self.timer_deadline()
    }

    /// The latest time (s) at which [`Live::due`] must be asked again, if nothing arrives.
    pub fn wake_at(&self) -> f64 {
        let timer = self.timer_deadline();
        self.pending
            .map_or(timer, |p| timer.min(p.arrival + self.merge_wait))
    }

    /// Runs one cycle at `now` (s) and returns the commands to send; report the send with
    /// [`Live::after_send`].
    pub fn cycle(&mut self, now: f64) -> &[RobotCmd] {
        let trigger = match self.pending.take() {
            Some(p) => {
                self.cycled_t = p.t;
                Trigger::Frame {
                    arrival: p.arrival,
                    t: p.t,
                }
            }
            None => Trigger::Timer {
                deadline: self.timer_deadline(),
            },
        };
        self.record_start(now, trigger);
        self.filter.expire(now);
        self.filter.world_at(now, &mut self.filtered);
        self.filter
            .world_at(self.controller.effect_time(now), &mut self.world);
        self.controller.compensate(&mut self.world, now);
        self.check_vision(now);
        if self.rows_pending && now > 0.3 && !self.world.robots.is_empty() {
            let ids: Vec<RobotId> = self.our_seen().collect();
            let ours = centroid(&self.filtered, self.team);
            let theirs = centroid(&self.filtered, self.team.opponent());
            let x = rows_x(self.team, ours, theirs);
            self.controller
                .set_targets(rows_targets(x, &self.field, &ids));
            self.rows = Some(report::RowsChoice {
                centroid_x: ours.map_or(0.0, |c| c.x),
                x,
                robots: ids.len(),
            });
            self.rows_pending = false;
        }
        // Losing every track is losing vision.
        let lost = self.world.robots.is_empty()
            || self
                .last_frame
                .is_none_or(|t| now - t > self.vision_timeout);
        self.lost = lost;
        self.mode = self.referee.mode(now);
        let why = if self.mode.0 == RefCommand::Halt {
            self.counters.halt_cycles += 1;
            Override::Halt
        } else if lost {
            self.counters.vision_timeout_cycles += 1;
            Override::VisionTimeout
        } else {
            Override::None
        };
        self.stopped = why != Override::None;
        self.controller
            .cycle(&self.world, now, self.mode.0, why, &mut self.cmds);
        self.contacts.observe(&self.filtered);
        for &id in self.controller.targets().keys() {
            if let Some(r) = self.filtered.robot(self.team, id) {
                self.settle.filtered(id, now, r.pos);
            }
        }
        self.record_arrivals(now);
        &self.cmds
    }

    fn our_seen(&self) -> impl Iterator<Item = RobotId> + '_ {
        self.world
            .robots
            .iter()
            .filter(|r| r.team == self.team)
            .map(|r| r.id)
    }

    fn record_start(&mut self, now: f64, trigger: Trigger) {
        if let Some(prev) = self.last_start {
            self.hists.loop_period.record(now - prev);
        }
        match trigger {
            Trigger::Frame { t, arrival } => {
                self.counters.vision_cycles += 1;
                self.hists.frame_wait.record((now - arrival).max(0.0));
                if let Some((s, pt)) = self.prev_frame_cycle {
                    self.hists.loop_jitter.record(((now - s) - (t - pt)).abs());
                }
                self.prev_frame_cycle = Some((now, t));
            }
            Trigger::Timer { deadline } => {
                self.counters.timer_cycles += 1;
                self.hists.timer_lateness.record((now - deadline).max(0.0));
                self.prev_frame_cycle = None;
            }
        }
        self.last_start = Some(now);
        self.current = Some((now, trigger));
    }

    fn check_vision(&mut self, now: f64) {
        if now < self.vision_grace || self.checked_vision {
            return;
        }
        self.checked_vision = true;
        self.vision_missing = self.last_frame.is_none();
        let n = self.counters.vision_packets;
        if n > 0 && self.last_frame.is_none() {
            self.warnings.push(format!(
                "{n} vision packets on {} in the first {:.1} s but no usable detection frame \
                 ({} did not decode, {} had implausible capture times): is --vision the \
                 vision source's address?",
                self.vision_addr,
                self.vision_grace,
                self.counters.vision_rejected,
                self.clocks.stats().implausible_frames
            ));
        }
        if n == 0 {
            self.warnings.push(format!(
                "no vision packet in the first {:.1} s on {}: is the vision source publishing \
                 there (SSL-Vision uses 224.5.23.2:10006, simulators usually 10020; set \
                 --vision), and does it arrive on that interface (--iface: 127.0.0.1 for a \
                 simulator on this machine, the address of the network card facing the \
                 field otherwise)?",
                self.vision_grace, self.vision_addr
            ));
        }
    }

    /// Whether the run saw no usable detection frame within [`RunConfig::vision_grace`].
    pub fn vision_missing(&self) -> bool {
        self.vision_missing
    }

    fn record_arrivals(&mut self, now: f64) {
        let mask = self
            .controller
            .targets()
            .keys()
            .filter(|&&id| self.controller.arrived(&self.filtered, id))
            .fold(0u16, |m, &id| m | 1u16.checked_shl(id).unwrap_or(0));
        if self.arrivals.len() == ARRIVAL_CYCLES {
            self.arrivals.pop_front();
        }
        self.arrivals.push_back((now, mask));
    }

    /// Reports that the cycle's commands were sent (`ok`) or failed, at `sent` (s).
    pub fn after_send(&mut self, sent: f64, ok: bool) {
        let Some((start, trigger)) = self.current.take() else {
            return;
        };
        if !ok {
            self.counters.send_errors += 1;
        }
        let busy = sent - start;
        self.hists.cycle_time.record(busy);
        self.interval.cycle(busy);
        if let Trigger::Frame { arrival, .. } = trigger {
            self.hists.latency.record(sent - arrival);
        }
        // Late by our own doing: commands out more than a period after the trigger.
        if sent - trigger.time() > self.period {
            self.counters.deadline_misses += 1;
        }
        if let Some(tap) = self.tap.as_mut() {
            let (world, planner) = (&self.world, self.controller.team_planner());
            let head = (start, self.team, self.field);
            let ball = world.ball.map(|b| b.pos);
            tap.offer(start, |f| {
                f.fill(head, &world.robots, ball, planner, self.stopped)
            });
        }
    }

    /// Stop commands for every robot we drive (for the shutdown).
    pub fn stop_commands(&self) -> Vec<RobotCmd> {
        self.controller
            .targets()
            .keys()
            .map(|&id| RobotCmd::moving(id, Motion::STOP))
            .collect()
    }

    /// The commands of the last cycle.
    pub fn commands(&self) -> &[RobotCmd] {
        &self.cmds
    }

    /// The team's controller (its team planner holds the last cycle's plans).
    pub fn controller(&self) -> &Controller {
        &self.controller
    }

    /// The world the team planner got in the last cycle: filtered and predicted to when its
    /// commands take effect.
    pub fn world(&self) -> &WorldState {
        &self.world
    }

    /// The filtered world at the last cycle's start (capture-time filter, constant velocity
    /// from the last frame to the cycle).
    pub fn filtered(&self) -> &WorldState {
        &self.filtered
    }

    /// Adds a warning (reported like the loop's own, kept in the summary).
    pub fn warn(&mut self, warning: String) {
        self.warnings.push(warning);
    }

    /// Warnings so far (newest last).
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// Counters so far.
    pub fn counters(&self) -> &Counters {
        &self.counters
    }

    /// Robots of ours at their target in at least half of the cycles of the last
    /// [`AT_TARGET_WINDOW`] s before `now`, and the ids of the others.
    fn at_target(&self, now: f64) -> (usize, Vec<RobotId>) {
        let window: Vec<u16> = self
            .arrivals
            .iter()
            .filter(|(t, _)| now - t <= AT_TARGET_WINDOW)
            .map(|&(_, m)| m)
            .collect();
        let mut not = Vec::new();
        for &id in self.controller.targets().keys() {
            let bit = 1u16.checked_shl(id).unwrap_or(0);
            let hits = window.iter().filter(|&&m| m & bit != 0).count();
            if window.is_empty() || 2 * hits < window.len() {
                not.push(id);
            }
        }
        (self.controller.targets().len() - not.len(), not)
    }
}

#[cfg(test)]
mod tests;

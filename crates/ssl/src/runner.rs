//! `run`: the AI on the network. Receives vision and referee, filters, runs the team's
//! control cycle and sends each robot its command, over the SSL simulation protocol or
//! grSim's legacy packets.
//!
//! Timing: a cycle runs as soon as a detection frame arrives (after the other cameras of the
//! same capture time, waiting at most [`RunConfig::merge_wait`]), and at the latest one
//! period and a quarter after the previous one, on the filter's prediction, so commands are streamed
//! at least at the loop rate even when vision is slower or missing. Against a simulator
//! publishing at 100 Hz the loop therefore runs at 100 Hz in step with vision.

use crate::control::{ControlParams, ControlStats, Controller, Override, Target};
use crate::filter::{FilterParams, FilterStats, VisionFilter, WorldState};
use crate::net::{self, NetError};
use crate::peer_sim::CRASH_SPEED;
use crate::wire::{
    decode_referee, decode_vision, encode_grsim_commands, encode_robot_control, GrSimCmd, Motion,
    RefCommand, RobotCmd,
};
use sslplan_world::{Field, RobotId, Team, ROBOT_RADIUS};
use std::collections::BTreeMap;
use std::io::ErrorKind;
use std::net::{Ipv4Addr, SocketAddrV4, UdpSocket};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Which command protocol to speak.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Protocol {
    /// The SSL simulation protocol (`RobotControl` to port 10301 blue / 10302 yellow).
    SslSim,
    /// grSim's legacy `grSim_Packet` (port 20011).
    GrSim,
}

/// Where the robots should go.
#[derive(Debug, Clone, PartialEq)]
pub enum Targets {
    /// The `rows` demo for the robots seen in the first frames.
    Rows,
    /// Explicit targets.
    Map(BTreeMap<RobotId, Target>),
}

/// Settings of `run`.
#[derive(Debug, Clone, PartialEq)]
pub struct RunConfig {
    /// Our team.
    pub team: Team,
    /// Vision address (default 224.5.23.2:10020).
    pub vision: SocketAddrV4,
    /// Referee address (default 224.5.23.1:10003), `None` to play without a referee.
    pub referee: Option<SocketAddrV4>,
    /// Interface to join multicast groups on (default 127.0.0.1).
    pub iface: Ipv4Addr,
    /// Where commands go (default 127.0.0.1 with the team's port).
    pub sim: SocketAddrV4,
    /// Command protocol.
    pub protocol: Protocol,
    /// Targets.
    pub targets: Targets,
    /// Loop period (s), default 0.01.
    pub period: f64,
    /// Longest wait for the other cameras of a frame (s), default 0.001.
    pub merge_wait: f64,
    /// Without vision for this long every robot brakes (s), default 0.2.
    pub vision_timeout: f64,
    /// Stop after this long (s).
    pub duration: Option<f64>,
    /// Control parameters.
    pub control: ControlParams,
    /// Filter parameters.
    pub filter: FilterParams,
}

impl RunConfig {
    /// Defaults for `team`: a local simulator speaking the simulation protocol.
    pub fn new(team: Team) -> Self {
        RunConfig {
            team,
            vision: net::SIM_VISION_ADDR,
            referee: Some(net::REFEREE_ADDR),
            iface: Ipv4Addr::LOCALHOST,
            sim: SocketAddrV4::new(Ipv4Addr::LOCALHOST, default_port(team, Protocol::SslSim)),
            protocol: Protocol::SslSim,
            targets: Targets::Rows,
            period: 0.01,
            merge_wait: 0.001,
            vision_timeout: 0.2,
            duration: None,
            control: ControlParams::default(),
            filter: FilterParams::default(),
        }
    }
}

/// The command port of `team` under `protocol`.
pub fn default_port(team: Team, protocol: Protocol) -> u16 {
    match (protocol, team) {
        (Protocol::SslSim, Team::Blue) => net::SIM_BLUE_PORT,
        (Protocol::SslSim, Team::Yellow) => net::SIM_YELLOW_PORT,
        (Protocol::GrSim, _) => net::GRSIM_COMMAND_PORT,
    }
}

/// Median, 99th percentile and maximum (ms).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Quantiles {
    /// Number of samples.
    pub count: usize,
    /// Median (ms).
    pub median_ms: f64,
    /// 99th percentile (ms).
    pub p99_ms: f64,
    /// Maximum (ms).
    pub max_ms: f64,
}

impl Quantiles {
    /// From samples in seconds (nearest-rank quantiles).
    pub fn of(samples: &mut [f64]) -> Self {
        if samples.is_empty() {
            return Quantiles::default();
        }
        samples.sort_by(f64::total_cmp);
        let q = |p: f64| {
            let rank = ((p * samples.len() as f64).ceil() as usize).clamp(1, samples.len());
            samples[rank - 1] * 1000.0
        };
        Quantiles {
            count: samples.len(),
            median_ms: q(0.5),
            p99_ms: q(0.99),
            max_ms: samples[samples.len() - 1] * 1000.0,
        }
    }
}

/// What `run` reports at the end (`--json`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RunSummary {
    /// Team.
    pub team: Team,
    /// Protocol used.
    pub protocol: Protocol,
    /// Wall-clock run time (s).
    pub duration_s: f64,
    /// Robots we drove.
    pub robots_controlled: usize,
    /// Of those, at their target at the end.
    pub targets_reached: usize,
    /// Ids not at their target at the end.
    pub not_reached: Vec<RobotId>,
    /// Robot-robot contacts seen in the filtered world (pairs closer than two radii).
    pub contacts: u64,
    /// Of those, with relative speed above 1.5 m/s (bot crashes).
    pub bot_crashes: u64,
    /// Loop period: time between cycle starts.
    pub loop_period: Quantiles,
    /// Loop jitter: |period - nominal period|.
    pub loop_jitter: Quantiles,
    /// From the arrival of the first vision packet a cycle used to all its commands sent.
    pub latency: Quantiles,
    /// Cycle time: cycle start to all commands sent (filter prediction, obstacles, planning
    /// of every robot, encoding, sending).
    pub cycle_time: Quantiles,
    /// Vision and referee packets received.
    pub packets_received: u64,
    /// Packets that did not decode (counted, ignored).
    pub packets_rejected: u64,
    /// Cycles that took longer than a period, or started more than half a period late.
    pub deadline_misses: u64,
    /// Cycles run.
    pub cycles: u64,
    /// Cycles with every robot braked because vision was missing.
    pub vision_timeout_cycles: u64,
    /// Cycles under HALT.
    pub halt_cycles: u64,
    /// Command packets that could not be sent.
    pub send_errors: u64,
    /// Vision filter counters.
    pub filter: FilterStats,
    /// Controller counters.
    pub control: ControlStats,
}

/// A live status line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Status {
    /// Vision packets per second over the last interval.
    pub vision_rate: f64,
    /// Robots seen (both teams).
    pub robots_seen: usize,
    /// Our robots at their target.
    pub reached: usize,
    /// Robots we drive.
    pub controlled: usize,
    /// Median cycle time over the last interval (ms): cycle start to commands sent.
    pub loop_ms: f64,
    /// Current referee command.
    pub referee: RefCommand,
}

/// Errors of `run`.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// A socket could not be set up.
    #[error(transparent)]
    Net(#[from] NetError),
    /// Nothing listens at the simulator address.
    #[error("no simulator at {0}: the port is closed (start `sslplan sim serve`, grSim or the ER-Force simulator, or pass --sim HOST:PORT)")]
    Unreachable(SocketAddrV4),
    /// Bad settings.
    #[error("{0}")]
    Config(String),
}

struct Sender {
    sock: UdpSocket,
    protocol: Protocol,
    team: Team,
    buf: Vec<u8>,
    grsim: Vec<GrSimCmd>,
}

impl Sender {
    fn send(&mut self, cmds: &[RobotCmd], world: &WorldState, t: f64) -> std::io::Result<()> {
        match self.protocol {
            Protocol::SslSim => encode_robot_control(cmds, &mut self.buf),
            Protocol::GrSim => {
                self.grsim.clear();
                for c in cmds {
                    let o = world
                        .robot(self.team, c.id)
                        .map(|r| r.orientation)
                        .unwrap_or(0.0);
                    let (forward, left, angular) = c
                        .motion
                        .and_then(|m| m.to_local(o))
                        .unwrap_or((0.0, 0.0, 0.0));
                    self.grsim.push(GrSimCmd {
                        id: c.id,
                        forward,
                        left,
                        angular,
                        kick_speed: 0.0,
                        spinner: false,
                    });
                }
                encode_grsim_commands(self.team, t, &self.grsim, &mut self.buf);
            }
        }
        self.sock.send(&self.buf).map(|_| ())
    }
}

/// Checks that something listens at the simulator address: sends an empty command and
/// watches for the "port unreachable" answer of a closed local port. grSim's legacy port
/// does not reply, so silence is accepted.
fn probe(sock: &UdpSocket, target: SocketAddrV4, protocol: Protocol) -> Result<(), RunError> {
    let mut buf = Vec::new();
    match protocol {
        Protocol::SslSim => encode_robot_control(&[], &mut buf),
        Protocol::GrSim => encode_grsim_commands(Team::Blue, 0.0, &[], &mut buf),
    }
    let refused = |e: &std::io::Error| e.kind() == ErrorKind::ConnectionRefused;
    if let Err(e) = sock.send(&buf) {
        return Err(if refused(&e) {
            RunError::Unreachable(target)
        } else {
            RunError::Net(NetError::Io {
                what: "send to",
                addr: target.to_string(),
                source: e,
            })
        });
    }
    let _ = sock.set_read_timeout(Some(Duration::from_millis(300)));
    let mut reply = [0u8; 2048];
    let r = sock.recv(&mut reply);
    let _ = sock.set_nonblocking(true);
    match r {
        Err(e) if refused(&e) => Err(RunError::Unreachable(target)),
        _ => Ok(()),
    }
}

/// Contacts in the filtered world: pairs closer than two robot radii, counted once per
/// contact, a crash when they close faster than 1.5 m/s.
#[derive(Debug, Default)]
struct ContactWatch {
    in_contact: Vec<((Team, RobotId), (Team, RobotId))>,
    now: Vec<((Team, RobotId), (Team, RobotId))>,
    contacts: u64,
    crashes: u64,
}

impl ContactWatch {
    fn observe(&mut self, w: &WorldState) {
        self.now.clear();
        for (i, a) in w.robots.iter().enumerate() {
            for b in &w.robots[i + 1..] {
                let d = b.pos - a.pos;
                let dist = d.length();
                if dist >= 2.0 * ROBOT_RADIUS {
                    continue;
                }
                let key = ((a.team, a.id), (b.team, b.id));
                if !self.in_contact.contains(&key) {
                    self.contacts += 1;
                    let n = d.try_normalize().unwrap_or(glam::DVec2::X);
                    if (a.vel - b.vel).dot(n) > CRASH_SPEED {
                        self.crashes += 1;
                    }
                }
                self.now.push(key);
            }
        }
        std::mem::swap(&mut self.in_contact, &mut self.now);
    }
}

/// Runs the AI until `stop` is set or the duration has passed, calling `status` about twice
/// a second. On the way out every robot is sent a stop command (a few times, UDP may drop).
pub fn run(
    cfg: &RunConfig,
    stop: &AtomicBool,
    mut status: impl FnMut(&Status),
) -> Result<RunSummary, RunError> {
    if !(cfg.period.is_finite() && cfg.period > 0.0 && cfg.period <= 1.0) {
        return Err(RunError::Config(format!(
            "loop period must be in (0, 1] s, got {}",
            cfg.period
        )));
    }
    let vision = net::receiver(cfg.vision, cfg.iface, None)?;
    let referee = cfg
        .referee
        .map(|a| net::receiver(a, cfg.iface, None))
        .transpose()?;
    if let Some(r) = &referee {
        r.set_nonblocking(true).map_err(|e| NetError::Io {
            what: "set non-blocking",
            addr: "referee".into(),
            source: e,
        })?;
    }
    let sock = net::client(cfg.sim)?;
    probe(&sock, cfg.sim, cfg.protocol)?;
    let mut sender = Sender {
        sock,
        protocol: cfg.protocol,
        team: cfg.team,
        buf: Vec::with_capacity(1024),
        grsim: Vec::with_capacity(16),
    };

    let period = Duration::from_secs_f64(cfg.period);
    let merge_wait = Duration::from_secs_f64(cfg.merge_wait.clamp(0.0, cfg.period / 2.0));
    // Without vision, a cycle runs this long after the previous one: a period plus a grace,
    // so that a frame arriving slightly late still triggers its own cycle instead of being
    // caught up by a prediction cycle just before it.
    let watchdog = period + Duration::from_secs_f64(cfg.period * 0.25);
    let mut filter = VisionFilter::new(cfg.filter);
    let mut field = Field::DIVISION_A;
    let initial_targets = match &cfg.targets {
        Targets::Map(m) => m.clone(),
        Targets::Rows => BTreeMap::new(),
    };
    let mut controller = Controller::new(cfg.team, field, cfg.control, initial_targets);
    let mut rows_pending = cfg.targets == Targets::Rows;
    let mut world = WorldState::default();
    let mut cmds: Vec<RobotCmd> = Vec::with_capacity(16);
    let mut buf = vec![0u8; 65_536];
    let mut ref_cmd = RefCommand::Play(-1);
    let mut contacts = ContactWatch::default();

    let start = Instant::now();
    let mut last_cycle = start;
    let mut last_vision: Option<Instant> = None;
    let mut pending_first: Option<Instant> = None;
    // Vision clock minus local clock (s), from the newest frames (smallest transport delay).
    let mut clock_offset: Option<f64> = None;
    let mut cameras_seen: BTreeMap<u32, f64> = BTreeMap::new();
    let mut frame_cams: Vec<u32> = Vec::with_capacity(8);
    let mut frame_t = f64::NEG_INFINITY;
    let mut cycled_frame_t = f64::NEG_INFINITY;

    let mut periods: Vec<f64> = Vec::with_capacity(1 << 14);
    let mut latencies: Vec<f64> = Vec::with_capacity(1 << 14);
    let mut cycle_times: Vec<f64> = Vec::with_capacity(256);
    let mut busy_all: Vec<f64> = Vec::with_capacity(1 << 14);
    let mut prev_cycle_start: Option<Instant> = None;
    let (mut received, mut rejected, mut misses, mut timeouts, mut halts, mut send_errors) =
        (0u64, 0u64, 0u64, 0u64, 0u64, 0u64);
    let mut last_status = start;
    let mut vision_in_interval = 0u64;

    'outer: loop {
        if stop.load(Ordering::Relaxed)
            || cfg
                .duration
                .is_some_and(|d| start.elapsed().as_secs_f64() >= d)
        {
            break;
        }
        // Wait for vision until the cycle deadline.
        let deadline = last_cycle + watchdog;
        let now = Instant::now();
        let mut trigger = now >= deadline;
        if !trigger {
            let _ = vision.set_read_timeout(Some((deadline - now).max(Duration::from_micros(50))));
            match vision.recv(&mut buf) {
                Ok(n) => {
                    let arrival = Instant::now();
                    received += 1;
                    vision_in_interval += 1;
                    match handle_vision(
                        &buf[..n],
                        arrival,
                        start,
                        &mut filter,
                        &mut field,
                        &mut controller,
                        &mut clock_offset,
                        &mut cameras_seen,
                    ) {
                        Some(Some(t)) => {
                            last_vision = Some(arrival);
                            pending_first.get_or_insert(arrival);
                            if t > frame_t + 1e-4 {
                                frame_t = t;
                                frame_cams.clear();
                            }
                            frame_cams.push(0);
                        }
                        Some(None) => {}
                        None => rejected += 1,
                    }
                    // Take the rest of this frame's cameras: what is queued, then briefly wait
                    // for cameras of this capture time that have not arrived yet.
                    let wait_until = arrival + merge_wait;
                    loop {
                        let _ = vision.set_nonblocking(true);
                        let got = vision.recv(&mut buf);
                        let _ = vision.set_nonblocking(false);
                        let n = match got {
                            Ok(n) => n,
                            Err(_) => {
                                let recent = cameras_seen
                                    .values()
                                    .filter(|&&t| t > frame_t - 0.5)
                                    .count();
                                let now = Instant::now();
                                if frame_cams.len() >= recent || now >= wait_until {
                                    break;
                                }
                                let _ = vision.set_read_timeout(Some(
                                    (wait_until - now).max(Duration::from_micros(20)),
                                ));
                                match vision.recv(&mut buf) {
                                    Ok(n) => n,
                                    Err(_) => break,
                                }
                            }
                        };
                        received += 1;
                        vision_in_interval += 1;
                        match handle_vision(
                            &buf[..n],
                            Instant::now(),
                            start,
                            &mut filter,
                            &mut field,
                            &mut controller,
                            &mut clock_offset,
                            &mut cameras_seen,
                        ) {
                            Some(None) => {}
                            Some(Some(t)) => {
                                let now = Instant::now();
                                last_vision = Some(now);
                                pending_first.get_or_insert(now);
                                if t > frame_t + 1e-4 {
                                    frame_t = t;
                                    frame_cams.clear();
                                }
                                frame_cams.push(0);
                            }
                            None => rejected += 1,
                        }
                        if stop.load(Ordering::Relaxed) {
                            break 'outer;
                        }
                    }
                    // A new capture time triggers a cycle; late cameras of a frame already
                    // used only update the filter.
                    trigger = pending_first.is_some() && frame_t > cycled_frame_t;
                }
                Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => {
                    trigger = true;
                }
                Err(_) => {
                    rejected += 1;
                }
            }
        }
        // Referee: whatever arrived.
        if let Some(r) = &referee {
            while let Ok(n) = r.recv(&mut buf) {
                received += 1;
                match decode_referee(&buf[..n]) {
                    Ok(s) => {
                        ref_cmd = s.command;
                        controller.set_referee(&s);
                    }
                    Err(_) => rejected += 1,
                }
            }
        }
        if !trigger {
            continue;
        }

        // ---- the cycle ----
        let cycle_start = Instant::now();
        if let Some(p) = prev_cycle_start {
            let dt = cycle_start.duration_since(p).as_secs_f64();
            periods.push(dt);
            if dt > cfg.period * 1.5 {
                misses += 1;
            }
        }
        prev_cycle_start = Some(cycle_start);
        last_cycle = cycle_start;
        cycled_frame_t = frame_t;
        let local_now = cycle_start.duration_since(start).as_secs_f64();
        let vision_now = local_now + clock_offset.unwrap_or(0.0);
        filter.world_at(vision_now, &mut world);
        if rows_pending && !world.robots.is_empty() && start.elapsed() > Duration::from_millis(300)
        {
            let ids: Vec<RobotId> = world
                .robots
                .iter()
                .filter(|r| r.team == cfg.team)
                .map(|r| r.id)
                .collect();
            controller.set_targets(crate::control::rows_targets(cfg.team, &field, &ids));
            rows_pending = false;
        }
        let vision_lost = last_vision
            .is_none_or(|t| cycle_start.duration_since(t).as_secs_f64() > cfg.vision_timeout);
        let why = if ref_cmd == RefCommand::Halt {
            halts += 1;
            Override::Halt
        } else if vision_lost {
            timeouts += 1;
            Override::VisionTimeout
        } else {
            Override::None
        };
        controller.cycle(&world, vision_now, ref_cmd, why, &mut cmds);
        if (!cmds.is_empty() || cfg.protocol == Protocol::SslSim)
            && sender.send(&cmds, &world, vision_now).is_err()
        {
            send_errors += 1;
        }
        let sent = Instant::now();
        if let Some(first) = pending_first.take() {
            latencies.push(sent.duration_since(first).as_secs_f64());
        }
        let busy = sent.duration_since(cycle_start).as_secs_f64();
        cycle_times.push(busy);
        busy_all.push(busy);
        if busy > cfg.period {
            misses += 1;
        }
        contacts.observe(&world);

        if sent.duration_since(last_status) >= Duration::from_millis(500) {
            let dt = sent.duration_since(last_status).as_secs_f64();
            let mut ct = std::mem::take(&mut cycle_times);
            let q = Quantiles::of(&mut ct);
            status(&Status {
                vision_rate: vision_in_interval as f64 / dt,
                robots_seen: world.robots.len(),
                reached: controller
                    .targets()
                    .keys()
                    .filter(|&&id| controller.arrived(&world, id))
                    .count(),
                controlled: controller.targets().len(),
                loop_ms: q.median_ms,
                referee: ref_cmd,
            });
            vision_in_interval = 0;
            last_status = sent;
            cycle_times = ct;
            cycle_times.clear();
        }
    }

    // Clean shutdown: stop every robot we drove.
    let stops: Vec<RobotCmd> = controller
        .targets()
        .keys()
        .map(|&id| RobotCmd::moving(id, Motion::STOP))
        .collect();
    for _ in 0..5 {
        let _ = sender.send(&stops, &world, 0.0);
        std::thread::sleep(Duration::from_millis(5));
    }

    let local_now = start.elapsed().as_secs_f64();
    filter.world_at(local_now + clock_offset.unwrap_or(0.0), &mut world);
    let not_reached: Vec<RobotId> = controller
        .targets()
        .keys()
        .copied()
        .filter(|&id| !controller.arrived(&world, id))
        .collect();
    let mut jitter: Vec<f64> = periods.iter().map(|p| (p - cfg.period).abs()).collect();
    Ok(RunSummary {
        team: cfg.team,
        protocol: cfg.protocol,
        duration_s: local_now,
        robots_controlled: controller.targets().len(),
        targets_reached: controller.targets().len() - not_reached.len(),
        not_reached,
        contacts: contacts.contacts,
        bot_crashes: contacts.crashes,
        loop_period: Quantiles::of(&mut periods),
        loop_jitter: Quantiles::of(&mut jitter),
        latency: Quantiles::of(&mut latencies),
        cycle_time: Quantiles::of(&mut busy_all),
        packets_received: received,
        packets_rejected: rejected,
        deadline_misses: misses,
        cycles: controller.stats().cycles,
        vision_timeout_cycles: timeouts,
        halt_cycles: halts,
        send_errors,
        filter: filter.stats(),
        control: controller.stats(),
    })
}

/// Decodes one vision packet into the filter; returns the capture time of its detection
/// (`Some(None)` for a geometry-only packet), `None` when rejected.
#[allow(clippy::too_many_arguments)]
fn handle_vision(
    bytes: &[u8],
    arrival: Instant,
    start: Instant,
    filter: &mut VisionFilter,
    field: &mut Field,
    controller: &mut Controller,
    clock_offset: &mut Option<f64>,
    cameras_seen: &mut BTreeMap<u32, f64>,
) -> Option<Option<f64>> {
    let p = decode_vision(bytes).ok()?;
    if let Some(g) = p.geometry {
        if g.field != *field {
            *field = g.field;
            controller.set_field(g.field);
        }
    }
    let Some(d) = p.detection else {
        return Some(None);
    };
    let local = arrival.duration_since(start).as_secs_f64();
    let sample = d.t_capture - local;
    // Largest offset = least delayed frame; let it decay slowly so clock drift is followed,
    // and jump when the source restarts.
    *clock_offset = Some(match *clock_offset {
        Some(o) if (sample - o).abs() < 0.5 => sample.max(o - 1e-5),
        _ => sample,
    });
    cameras_seen.insert(d.camera_id, d.t_capture);
    filter.add_frame(&d);
    Some(Some(d.t_capture))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_by_nearest_rank() {
        // 1..=200 ms: median rank 100, p99 rank 198.
        let mut v: Vec<f64> = (1..=200).rev().map(|k| k as f64 / 1000.0).collect();
        let q = Quantiles::of(&mut v);
        assert_eq!(q.count, 200);
        assert!((q.median_ms - 100.0).abs() < 1e-9);
        assert!((q.p99_ms - 198.0).abs() < 1e-9);
        assert!((q.max_ms - 200.0).abs() < 1e-9);
        assert_eq!(Quantiles::of(&mut []), Quantiles::default());
    }

    #[test]
    fn filtered_contacts_counted_once_and_crash_by_closing_speed() {
        let robot = |team, id, x: f64, vx: f64| crate::filter::TrackedRobot {
            team,
            id,
            pos: glam::DVec2::new(x, 0.0),
            vel: glam::DVec2::new(vx, 0.0),
            orientation: 0.0,
            angular_vel: 0.0,
            last_seen: 0.0,
        };
        let mut w = ContactWatch::default();
        // 0.17 m apart (< 0.18), closing at 2 m/s: one contact, one crash.
        let mut world = WorldState {
            robots: vec![
                robot(Team::Blue, 1, 0.0, 1.0),
                robot(Team::Yellow, 2, 0.17, -1.0),
            ],
            ..Default::default()
        };
        w.observe(&world);
        w.observe(&world);
        assert_eq!((w.contacts, w.crashes), (1, 1));
        // Apart, then touching again slowly: a second contact, no crash.
        world.robots[1].pos.x = 0.5;
        w.observe(&world);
        world.robots[1] = robot(Team::Yellow, 2, 0.175, 0.0);
        world.robots[0].vel.x = 0.2;
        w.observe(&world);
        assert_eq!((w.contacts, w.crashes), (2, 1));
    }
}

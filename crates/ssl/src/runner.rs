//! `run`: the AI on the network. Receives vision and referee, filters, runs the team's
//! control cycle and sends each robot its command, over the SSL simulation protocol or
//! grSim's legacy packets.
//!
//! This module is the network shell: sockets, waiting and sending. The loop's logic (when
//! to cycle, the filter, the camera clocks, the referee, the statistics) is
//! [`crate::live::Live`], driven here by the wall clock and in tests by an injected one.
//!
//! Waiting uses `ppoll(2)` on all three sockets (vision, referee, the simulator's answers)
//! with a nanosecond timeout, so the timer keeps its deadline to the scheduler's precision; a
//! socket receive timeout is rounded to the kernel's tick (a 12.5 ms timeout waited 23.6 ms).
//! The achieved figure is in the summary (`timer_lateness`). On the way out every robot is
//! sent a stop command, whatever ended the run.

use crate::control::{ControlParams, Target};
use crate::filter::{FilterParams, WorldState};
use crate::live::Live;
pub use crate::live::{RunSummary, Status};
use crate::net::{self, NetError};
pub use crate::stats::Quantiles;
use crate::wire::{encode_grsim_commands, encode_robot_control, GrSimCmd, RobotCmd};
use sslplan_world::{RobotId, Team};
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
    /// Referee address (default 224.5.23.1:10003), `None` to play without a referee. With a
    /// referee, robots stay halted until its first valid packet.
    pub referee: Option<SocketAddrV4>,
    /// Without a referee packet for this long robots fall back to STOP (s), default 1.
    pub referee_silence: f64,
    /// Follow only this referee `source_identifier` (default: the first one seen).
    pub referee_source: Option<String>,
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
    /// Without any vision packet for this long after the start, warn (s), default 2.
    pub vision_grace: f64,
    /// End the run (the CLI: with an error) when the warning above is given.
    pub require_vision: bool,
    /// Control parameters.
    pub control: ControlParams,
    /// Filter parameters.
    pub filter: FilterParams,
    /// Run the loop's thread under `SCHED_FIFO` at this priority (1..=99), so that other
    /// programs on the machine (a browser showing the view) cannot delay it; where the
    /// system refuses, a warning and normal priority ([`crate::sched::realtime`]).
    pub realtime: Option<i32>,
}

impl RunConfig {
    /// Defaults for `team`: a local simulator speaking the simulation protocol.
    pub fn new(team: Team) -> Self {
        RunConfig {
            team,
            vision: net::SIM_VISION_ADDR,
            referee: Some(net::REFEREE_ADDR),
            referee_silence: 1.0,
            referee_source: None,
            iface: Ipv4Addr::LOCALHOST,
            sim: SocketAddrV4::new(Ipv4Addr::LOCALHOST, default_port(team, Protocol::SslSim)),
            protocol: Protocol::SslSim,
            targets: Targets::Rows,
            period: 0.01,
            merge_wait: 0.001,
            vision_timeout: 0.2,
            duration: None,
            vision_grace: 2.0,
            require_vision: false,
            control: ControlParams::default(),
            filter: FilterParams::default(),
            realtime: None,
        }
    }
}

/// The loop's latency calibration (s): [`FilterParams::vision_delay`] and
/// [`ControlParams::command_delay`], set alike for `run` and the closed-loop evaluation.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Latency {
    /// From capture to arrival of a vision frame (s).
    pub vision: f64,
    /// From sending a command to the robot driving it (s).
    pub command: f64,
}

impl Default for Latency {
    fn default() -> Self {
        Latency {
            vision: FilterParams::default().vision_delay,
            command: ControlParams::default().command_delay,
        }
    }
}

impl Latency {
    /// Checks the values: finite, in [0, 0.5] s.
    pub fn validate(&self) -> Result<(), String> {
        for (name, v) in [("vision", self.vision), ("command", self.command)] {
            if !(v.is_finite() && (0.0..=0.5).contains(&v)) {
                return Err(format!("{name} delay must be in [0, 0.5] s, got {v}"));
            }
        }
        Ok(())
    }

    /// Sets the latency of `cfg`.
    pub fn apply(&self, cfg: &mut RunConfig) {
        cfg.filter.vision_delay = self.vision;
        cfg.control.command_delay = self.command;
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

/// What `run` tells its caller while it runs.
#[derive(Debug, Clone, Copy)]
pub enum Report<'a> {
    /// The status line, about twice a second.
    Status(&'a Status),
    /// A warning (also kept in the summary).
    Warning(&'a str),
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

impl RunConfig {
    fn check(&self) -> Result<(), RunError> {
        let bad = |what: &str, v: f64| Err(RunError::Config(format!("{what}, got {v}")));
        if !(self.period.is_finite() && self.period > 0.0 && self.period <= 1.0) {
            return bad("loop period must be in (0, 1] s", self.period);
        }
        if !(self.referee_silence.is_finite() && self.referee_silence > 0.0) {
            return bad("referee silence must be > 0 s", self.referee_silence);
        }
        if !(self.vision_grace.is_finite() && self.vision_grace >= 0.0) {
            return bad("vision grace must be >= 0 s", self.vision_grace);
        }
        Ok(())
    }
}

/// Most datagrams taken from one socket before the loop looks at its deadline again.
const MAX_DRAIN: usize = 256;

/// The receiving side: vision, referee, the simulator's answers.
struct Inbox {
    vision: UdpSocket,
    referee: Option<UdpSocket>,
    sim: UdpSocket,
    buf: Vec<u8>,
}

impl Inbox {
    /// Feeds everything queued to `live`, at most [`MAX_DRAIN`] datagrams per socket.
    fn drain(&mut self, live: &mut Live, clock: &Instant) {
        let now = || clock.elapsed().as_secs_f64();
        for _ in 0..MAX_DRAIN {
            match self.vision.recv(&mut self.buf) {
                Ok(n) => live.on_vision(&self.buf[..n], now()),
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(_) => break,
            }
        }
        if let Some(r) = &self.referee {
            for _ in 0..MAX_DRAIN {
                match r.recv(&mut self.buf) {
                    Ok(n) => live.on_referee(&self.buf[..n], now()),
                    Err(e) if e.kind() == ErrorKind::Interrupted => {}
                    Err(_) => break,
                }
            }
        }
        for _ in 0..MAX_DRAIN {
            match self.sim.recv(&mut self.buf) {
                Ok(n) => live.on_sim_reply(&self.buf[..n]),
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                // WouldBlock, or the ICMP answer of a simulator that went away.
                Err(_) => break,
            }
        }
    }

    /// Waits until a socket is readable or `timeout` (s) has passed.
    fn wait(&self, timeout: f64) {
        let timeout = timeout.clamp(0.0, 1.0);
        #[cfg(target_os = "linux")]
        {
            use std::os::fd::AsRawFd;
            let fd = |s: &UdpSocket| libc::pollfd {
                fd: s.as_raw_fd(),
                events: libc::POLLIN,
                revents: 0,
            };
            let mut fds = [fd(&self.vision), fd(&self.sim), fd(&self.sim)];
            if let Some(r) = &self.referee {
                fds[2] = fd(r);
            }
            let ts = libc::timespec {
                tv_sec: 0,
                tv_nsec: ((timeout.min(0.999_999_999) * 1e9) as libc::c_long),
            };
            // SAFETY: `fds` is a valid array of `fds.len()` pollfd structs, `ts` a valid
            // timespec, and a null signal mask leaves the mask unchanged; ppoll only writes
            // `revents`.
            unsafe {
                libc::ppoll(
                    fds.as_mut_ptr(),
                    fds.len() as libc::nfds_t,
                    &ts,
                    std::ptr::null(),
                );
            }
        }
        #[cfg(not(target_os = "linux"))]
        std::thread::sleep(Duration::from_secs_f64(timeout.min(0.001)));
    }
}

fn nonblocking(s: &UdpSocket, what: &'static str) -> Result<(), NetError> {
    s.set_nonblocking(true).map_err(|e| NetError::Io {
        what: "set non-blocking",
        addr: what.into(),
        source: e,
    })
}

/// Runs the AI until `stop` is set, the duration has passed, or (with
/// [`RunConfig::require_vision`]) no vision arrived in time. Calls `report` with the status
/// about twice a second and with each warning. On the way out every robot is sent a stop
/// command (a few times, UDP may drop).
pub fn run(
    cfg: &RunConfig,
    stop: &AtomicBool,
    report: impl FnMut(Report<'_>),
) -> Result<RunSummary, RunError> {
    run_with_tap(cfg, stop, report, None)
}

/// [`run`], handing every cycle's frame to a viewer through `tap` (never waiting for it).
pub fn run_with_tap(
    cfg: &RunConfig,
    stop: &AtomicBool,
    mut report: impl FnMut(Report<'_>),
    tap: Option<crate::live::tap::FrameTap>,
) -> Result<RunSummary, RunError> {
    cfg.check()?;
    let vision = net::receiver(cfg.vision, cfg.iface, None)?;
    nonblocking(&vision, "vision")?;
    let referee = cfg
        .referee
        .map(|a| net::receiver(a, cfg.iface, None))
        .transpose()?;
    if let Some(r) = &referee {
        nonblocking(r, "referee")?;
    }
    let sock = net::client(cfg.sim)?;
    probe(&sock, cfg.sim, cfg.protocol)?;
    nonblocking(&sock, "simulator")?;
    let mut inbox = Inbox {
        vision,
        referee,
        sim: sock.try_clone().map_err(|e| NetError::Io {
            what: "clone socket for",
            addr: cfg.sim.to_string(),
            source: e,
        })?,
        buf: vec![0u8; 65_536],
    };
    let mut sender = Sender {
        sock,
        protocol: cfg.protocol,
        team: cfg.team,
        buf: Vec::with_capacity(1024),
        grsim: Vec::with_capacity(16),
    };
    let clock = Instant::now();
    let now = || clock.elapsed().as_secs_f64();
    let mut live = Live::new(cfg);
    if let Some(tap) = tap {
        live.set_tap(tap);
    }
    if let Some(priority) = cfg.realtime {
        if let Err(e) = crate::sched::realtime(priority) {
            live.warn(format!("--realtime: {e}"));
        }
    }
    let scheduling = crate::sched::describe();
    let (mut next_status, mut warned) = (0.5, 0);
    loop {
        let done = cfg.duration.is_some_and(|d| now() >= d);
        if stop.load(Ordering::Relaxed) || done {
            break;
        }
        inbox.drain(&mut live, &clock);
        let t = now();
        if !live.due(t) {
            inbox.wait(live.wake_at() - t);
            continue;
        }
        live.cycle(t);
        let sent = sender.send(live.commands(), live.world(), t).is_ok();
        live.after_send(now(), sent);
        for w in &live.warnings()[warned..] {
            report(Report::Warning(w));
        }
        warned = live.warnings().len();
        if cfg.require_vision && live.vision_missing() {
            break;
        }
        if t >= next_status {
            report(Report::Status(&live.status(t)));
            next_status = t + 0.5;
        }
    }
    // Clean shutdown: stop every robot we drove.
    let stops = live.stop_commands();
    for _ in 0..5 {
        let _ = sender.send(&stops, live.world(), now());
        std::thread::sleep(Duration::from_millis(5));
        inbox.drain(&mut live, &clock);
    }
    let mut summary = live.summary(now());
    summary.scheduling = scheduling;
    Ok(summary)
}

//! `sim serve`: the peer simulator on the network. Publishes SSL-Vision wrapper packets
//! (multicast by default, through loopback) and accepts simulation-protocol robot control
//! (blue and yellow ports), simulator control, and grSim's legacy command packets. The
//! world, its cameras and the realism profile are the one simulator's ([`PeerSim`] adapts
//! them to the wire); frames leave after the profile's vision delay.

use crate::net::{self, NetError};
use crate::peer_sim::{ContactStats, PeerSim, PeerSimConfig};
use crate::proto;
use crate::wire::{decode_grsim_commands, decode_robot_control, decode_simulator_command};
use prost::Message;
use sslplan_world::Team;
use std::io::ErrorKind;
use std::net::{Ipv4Addr, SocketAddrV4, UdpSocket};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Network and timing settings of `sim serve`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServeConfig {
    /// The simulated world.
    pub sim: PeerSimConfig,
    /// Where vision goes (default 224.5.23.2:10020).
    pub vision_addr: SocketAddrV4,
    /// Interface multicast leaves through (default 127.0.0.1).
    pub vision_iface: Ipv4Addr,
    /// Multicast TTL (default 1).
    pub ttl: u32,
    /// Address the command ports listen on (default 127.0.0.1).
    pub bind: Ipv4Addr,
    /// Simulator control port (default 10300).
    pub control_port: u16,
    /// Blue robot control port (default 10301).
    pub blue_port: u16,
    /// Yellow robot control port (default 10302).
    pub yellow_port: u16,
    /// grSim legacy command port (default 20011), `None` to not listen.
    pub grsim_port: Option<u16>,
    /// Vision frames per second (default 100).
    pub vision_rate: f64,
    /// Physics steps per vision frame (default 5).
    pub substeps: u32,
    /// Geometry is published every this many seconds (default 1).
    pub geometry_period: f64,
    /// Stop after this long (s), `None` to run until stopped.
    pub duration: Option<f64>,
}

impl ServeConfig {
    /// Defaults: the league's simulator endpoints on loopback.
    pub fn new(sim: PeerSimConfig) -> Self {
        ServeConfig {
            sim,
            vision_addr: net::SIM_VISION_ADDR,
            vision_iface: Ipv4Addr::LOCALHOST,
            ttl: 1,
            bind: Ipv4Addr::LOCALHOST,
            control_port: net::SIM_CONTROL_PORT,
            blue_port: net::SIM_BLUE_PORT,
            yellow_port: net::SIM_YELLOW_PORT,
            grsim_port: Some(net::GRSIM_COMMAND_PORT),
            vision_rate: 100.0,
            substeps: 5,
            geometry_period: 1.0,
            duration: None,
        }
    }
}

/// What `sim serve` did.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct ServeSummary {
    /// Vision frames published (each one packet per camera).
    pub frames: u64,
    /// Frames that started late by more than one period (skipped ahead).
    pub late_frames: u64,
    /// Command and control packets received.
    pub packets_received: u64,
    /// Packets that did not decode (counted, ignored).
    pub packets_rejected: u64,
    /// Robot commands applied.
    pub commands_applied: u64,
    /// Robot commands lost on purpose (the realism profile's `command_loss`).
    pub commands_lost: u64,
    /// Simulated time at the end (s).
    pub sim_time: f64,
    /// Robot-robot contacts and crashes.
    pub contacts: ContactStats,
    /// The first contacts (at most 256).
    pub contact_log: Vec<crate::peer_sim::ContactEvent>,
    /// Time between the starts of consecutive vision frames (wall clock).
    pub frame_interval: crate::stats::Quantiles,
    /// Closest approach of a blue and a yellow robot, centre to centre, true positions at
    /// every vision frame (m); `null` without robots of both teams. Under 0.5 m the teams
    /// crossed (issue 17).
    pub closest_teams_m: Option<f64>,
}

/// The smallest centre distance between a blue and a yellow robot of `sim` (m).
fn closest_teams(sim: &PeerSim) -> Option<f64> {
    let of = |team| sim.robots.iter().filter(move |r| r.team == team);
    of(Team::Blue)
        .flat_map(|b| of(Team::Yellow).map(move |y| (b.pos - y.pos).length()))
        .reduce(f64::min)
}

/// The serve loop's clock: seconds since the start of the run, and a way to wait.
pub trait Clock {
    /// The time now (s).
    fn now(&mut self) -> f64;
    /// Waits until [`Clock::now`] reaches `t` (s); may return early (the loop asks again).
    fn sleep_until(&mut self, t: f64);
}

/// The machine's monotonic clock, from its creation.
#[derive(Debug, Clone, Copy)]
pub struct WallClock {
    start: Instant,
}

impl WallClock {
    /// A clock at 0 now.
    pub fn new() -> Self {
        WallClock {
            start: Instant::now(),
        }
    }
}

impl Default for WallClock {
    fn default() -> Self {
        Self::new()
    }
}

impl Clock for WallClock {
    fn now(&mut self) -> f64 {
        self.start.elapsed().as_secs_f64()
    }

    fn sleep_until(&mut self, t: f64) {
        let wait = t - self.now();
        if wait > 0.0 && wait.is_finite() {
            std::thread::sleep(Duration::from_secs_f64(wait));
        }
    }
}

/// Where the loop's vision datagrams go.
type VisionSink = Box<dyn FnMut(&[u8]) + Send>;

/// The bound sockets of a server (bind first, so a caller can start clients right after).
pub struct Server {
    cfg: ServeConfig,
    /// Publishes one vision datagram (to `cfg.vision_addr`; tests record instead).
    vision: VisionSink,
    control: UdpSocket,
    blue: UdpSocket,
    yellow: UdpSocket,
    grsim: Option<UdpSocket>,
    /// The simulation; public so tests and callers can inspect or set it up before running.
    pub sim: PeerSim,
}

fn bind(ip: Ipv4Addr, port: u16) -> Result<UdpSocket, NetError> {
    let addr = SocketAddrV4::new(ip, port);
    let s = UdpSocket::bind(addr).map_err(|source| NetError::Io {
        what: "bind (is another simulator running?)",
        addr: addr.to_string(),
        source,
    })?;
    s.set_nonblocking(true).map_err(|source| NetError::Io {
        what: "set non-blocking",
        addr: addr.to_string(),
        source,
    })?;
    Ok(s)
}

impl Server {
    /// Binds every socket of `cfg`.
    pub fn bind(cfg: ServeConfig) -> Result<Self, NetError> {
        let vision = net::sender(cfg.vision_iface, cfg.ttl)?;
        let dest = cfg.vision_addr;
        Ok(Server {
            vision: Box::new(move |bytes: &[u8]| {
                // A full send buffer or an unreachable network: the datagram is lost, as
                // on a real network.
                let _ = vision.send_to(bytes, dest);
            }),
            control: bind(cfg.bind, cfg.control_port)?,
            blue: bind(cfg.bind, cfg.blue_port)?,
            yellow: bind(cfg.bind, cfg.yellow_port)?,
            grsim: cfg.grsim_port.map(|p| bind(cfg.bind, p)).transpose()?,
            sim: PeerSim::new(cfg.sim),
            cfg,
        })
    }

    fn drain(&mut self, buf: &mut [u8], out: &mut ServeSummary) {
        let mut reply = Vec::new();
        for which in 0..4 {
            loop {
                let sock = match which {
                    0 => &self.control,
                    1 => &self.blue,
                    2 => &self.yellow,
                    _ => match &self.grsim {
                        Some(s) => s,
                        None => break,
                    },
                };
                let (n, from) = match sock.recv_from(buf) {
                    Ok(x) => x,
                    Err(e) if e.kind() == ErrorKind::WouldBlock => break,
                    Err(e) if e.kind() == ErrorKind::Interrupted => continue,
                    // ICMP errors of earlier replies and the like: skip.
                    Err(_) => break,
                };
                out.packets_received += 1;
                let bytes = &buf[..n];
                match which {
                    0 => match decode_simulator_command(bytes) {
                        Ok(c) => {
                            self.sim.apply_control(&c);
                            reply.clear();
                            let _ = proto::SimulatorResponse { errors: vec![] }.encode(&mut reply);
                            let _ = sock.send_to(&reply, from);
                        }
                        Err(_) => out.packets_rejected += 1,
                    },
                    1 | 2 => {
                        let team = if which == 1 { Team::Blue } else { Team::Yellow };
                        match decode_robot_control(bytes) {
                            Ok(cmds) => {
                                out.commands_applied += self.sim.apply_commands(team, &cmds) as u64;
                                let resp = proto::RobotControlResponse {
                                    errors: vec![],
                                    feedback: cmds
                                        .iter()
                                        .map(|c| proto::RobotFeedback {
                                            id: c.id,
                                            dribbler_ball_contact: Some(false),
                                            custom: None,
                                        })
                                        .collect(),
                                };
                                reply.clear();
                                let _ = resp.encode(&mut reply);
                                let _ = sock.send_to(&reply, from);
                            }
                            Err(_) => out.packets_rejected += 1,
                        }
                    }
                    _ => match decode_grsim_commands(bytes) {
                        Ok((team, cmds)) => {
                            out.commands_applied += self.sim.apply_commands(team, &cmds) as u64;
                        }
                        Err(_) => out.packets_rejected += 1,
                    },
                }
            }
        }
    }

    /// Runs until `stop` is set or the configured duration has passed.
    pub fn run(self, stop: &AtomicBool) -> ServeSummary {
        self.run_observed(stop, |_| {})
    }

    /// [`Server::run`], showing the world to `observe` after every frame (the live field
    /// view; it must not block).
    pub fn run_observed(self, stop: &AtomicBool, observe: impl FnMut(&PeerSim)) -> ServeSummary {
        self.run_clocked(stop, observe, &mut WallClock::new())
    }

    /// [`Server::run_observed`] on `clock`. The loop wakes at the next vision frame or at the
    /// next delayed packet's due time, whichever comes first, so that packets leave the
    /// profile's delay after their frame (divided by the simulation speed, as simulated
    /// time runs that much faster), not at the next frame after it.
    pub fn run_clocked(
        mut self,
        stop: &AtomicBool,
        mut observe: impl FnMut(&PeerSim),
        clock: &mut impl Clock,
    ) -> ServeSummary {
        let mut out = ServeSummary::default();
        let rate = if self.cfg.vision_rate.is_finite() && self.cfg.vision_rate > 0.0 {
            self.cfg.vision_rate.min(1000.0)
        } else {
            100.0
        };
        let period = 1.0 / rate;
        let substeps = self.cfg.substeps.clamp(1, 100);
        let mut next = clock.now();
        let mut last_geometry: Option<f64> = None;
        let mut buf = vec![0u8; 65_536];
        let mut bytes = Vec::with_capacity(4096);
        let mut prev_frame: Option<f64> = None;
        let mut intervals = crate::stats::Histogram::new();
        let delay = self.sim.config().realism.total_delay_s();
        // Due times on the loop's clock (s).
        let mut in_flight: sslplan_sim::vision::DelayLine<Vec<u8>> = Default::default();
        loop {
            let now = clock.now();
            if stop.load(Ordering::Relaxed) || self.cfg.duration.is_some_and(|d| now >= d) {
                break;
            }
            let wake = in_flight.next_due().map_or(next, |due| due.min(next));
            if now < wake {
                clock.sleep_until(wake);
                continue;
            }
            if now >= next {
                next += period;
                if now > next {
                    // More than a period late (machine busy): do not try to catch up in a burst.
                    out.late_frames += 1;
                    next = now + period;
                }
                self.frame(rate, substeps, &mut buf, &mut out, &mut observe);
                if let Some(p) = prev_frame {
                    intervals.record(now - p);
                }
                prev_frame = Some(now);
                if last_geometry.is_none_or(|t| now - t >= self.cfg.geometry_period) {
                    last_geometry = Some(now);
                    bytes.clear();
                    let _ = self.sim.geometry_packet().encode(&mut bytes);
                    (self.vision)(&bytes);
                }
                // Simulated time runs `speed` times faster than the clock: so does the delay.
                let speed = self.sim.speed;
                let due = now + if speed > 0.0 { delay / speed } else { delay };
                for mut p in self.sim.detection_packets() {
                    if let Some(d) = p.detection.as_mut() {
                        d.t_sent = self.sim.time + self.sim.config().realism.processing_delay_s;
                    }
                    in_flight.push(due, p.encode_to_vec());
                }
                out.frames += 1;
            }
            while let Some(b) = in_flight.pop_due(now) {
                (self.vision)(&b);
            }
        }
        out.sim_time = self.sim.time;
        out.contacts = self.sim.contact_stats();
        out.commands_lost = self.sim.commands_lost();
        out.contact_log = self.sim.contact_log.clone();
        out.frame_interval = intervals.quantiles();
        out
    }

    /// One vision frame: the commands that arrived, the physics steps of one period, the
    /// observer.
    fn frame(
        &mut self,
        rate: f64,
        substeps: u32,
        buf: &mut [u8],
        out: &mut ServeSummary,
        observe: &mut impl FnMut(&PeerSim),
    ) {
        self.drain(buf, out);
        let dt = self.sim.speed / rate / f64::from(substeps);
        for _ in 0..substeps {
            self.sim.step(dt);
        }
        observe(&self.sim);
        if let Some(d) = closest_teams(&self.sim) {
            out.closest_teams_m = Some(out.closest_teams_m.map_or(d, |c| c.min(d)));
        }
    }
}

#[cfg(test)]
mod tests;

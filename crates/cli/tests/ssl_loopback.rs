//! End-to-end over loopback UDP with the `sslplan run` binary: the test is the simulator (the
//! built-in one, in process) and the game controller, on ephemeral unicast ports. The tests
//! assert behaviour (robots moved, HALT stops them, vision loss brakes, every signal gives
//! stop commands and a summary), never speed: each phase waits for its event with a generous
//! bound. The loop's logic and timing are tested on an injected clock in `sslplan-ssl`.

mod common;
use common::free_port;
use prost::Message;
use sslplan_ssl::peer_sim::{PeerSim, PeerSimConfig};
use sslplan_ssl::proto;
use sslplan_ssl::wire::{decode_grsim_commands, decode_robot_control, Motion, RobotCmd};
use sslplan_world::{Division, Team};
use std::net::UdpSocket;
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// The simulator and game controller side of a test.
struct Field {
    sim: PeerSim,
    commands: UdpSocket,
    tx: UdpSocket,
    vision_port: u16,
    referee_port: u16,
    vision_on: bool,
    /// Commands come as grSim's legacy packets (else the simulation protocol).
    grsim: bool,
    referee: Option<proto::referee::Command>,
    last_step: Instant,
    last_referee: Instant,
    /// Command packets received, newest last.
    received: Vec<Vec<RobotCmd>>,
    json: PathBuf,
}

impl Field {
    fn new(name: &str) -> Self {
        let commands = UdpSocket::bind("127.0.0.1:0").unwrap();
        commands.set_nonblocking(true).unwrap();
        let json = std::env::temp_dir().join(format!("sslplan-{name}-{}.json", std::process::id()));
        let _ = std::fs::remove_file(&json);
        Field {
            sim: PeerSim::new(PeerSimConfig::new(Division::DivisionB)),
            commands,
            tx: UdpSocket::bind("127.0.0.1:0").unwrap(),
            vision_port: free_port(),
            referee_port: free_port(),
            vision_on: true,
            grsim: false,
            referee: None,
            last_step: Instant::now(),
            last_referee: Instant::now(),
            received: Vec::new(),
            json,
        }
    }

    /// `sslplan run --team blue` against this field, with `extra` arguments.
    fn spawn_run(&self, extra: &[&str]) -> Child {
        let port = self.commands.local_addr().unwrap().port();
        Command::new(env!("CARGO_BIN_EXE_sslplan"))
            .args(["run", "--team", "blue", "--quiet"])
            .args(["--vision", &format!("127.0.0.1:{}", self.vision_port)])
            .args(["--sim", &format!("127.0.0.1:{port}")])
            .args(["--json", self.json.to_str().unwrap()])
            .args(extra)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    }

    /// One simulator step of the real time since the last one: commands in (answered),
    /// vision out, the referee every 50 ms.
    fn step(&mut self) {
        std::thread::sleep(Duration::from_millis(5));
        let mut buf = [0u8; 65_536];
        while let Ok((n, from)) = self.commands.recv_from(&mut buf) {
            let cmds = if self.grsim {
                decode_grsim_commands(&buf[..n]).ok().map(|(_, c)| c)
            } else {
                decode_robot_control(&buf[..n]).ok()
            };
            if let Some(cmds) = cmds {
                self.sim.apply_commands(Team::Blue, &cmds);
                let reply = proto::RobotControlResponse::default().encode_to_vec();
                let _ = self.commands.send_to(&reply, from);
                self.received.push(cmds);
            }
        }
        let dt = self.last_step.elapsed().as_secs_f64().min(0.05);
        self.last_step = Instant::now();
        self.sim.step(dt);
        if self.vision_on {
            for p in self.sim.detection_packets() {
                let _ = self
                    .tx
                    .send_to(&p.encode_to_vec(), ("127.0.0.1", self.vision_port));
            }
        }
        if let Some(cmd) = self.referee {
            if self.last_referee.elapsed() >= Duration::from_millis(50) {
                self.last_referee = Instant::now();
                let r = proto::Referee {
                    packet_timestamp: 1,
                    stage: proto::referee::Stage::NormalFirstHalf as i32,
                    command: cmd as i32,
                    command_counter: 1,
                    command_timestamp: 1,
                    source_identifier: Some("test".into()),
                    ..Default::default()
                };
                let _ = self
                    .tx
                    .send_to(&r.encode_to_vec(), ("127.0.0.1", self.referee_port));
            }
        }
    }

    /// Steps until `done` holds, at most `bound` of wall time (a generous bound, not a target).
    fn until(&mut self, what: &str, bound: f64, mut done: impl FnMut(&Field) -> bool) {
        let t0 = Instant::now();
        while !done(self) {
            assert!(
                t0.elapsed().as_secs_f64() < bound,
                "{what}: not within {bound} s"
            );
            self.step();
        }
    }

    fn blue_speed(&self) -> f64 {
        self.sim
            .robots
            .iter()
            .filter(|r| r.team == Team::Blue)
            .map(|r| r.vel.length())
            .fold(0.0, f64::max)
    }

    fn all_stop(cmds: &[RobotCmd], n: usize) -> bool {
        cmds.len() == n && cmds.iter().all(|c| c.motion == Some(Motion::STOP))
    }

    fn summary(&self) -> serde_json::Value {
        let text = std::fs::read_to_string(&self.json).expect("summary written");
        serde_json::from_str(&text).unwrap()
    }
}

fn signal(child: &Child, sig: &str) {
    let ok = Command::new("kill")
        .args([&format!("-{sig}"), &child.id().to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
}

#[test]
fn run_moves_robots_obeys_halt_brakes_without_vision_and_stops_on_sigterm() {
    let mut f = Field::new("e2e");
    let rp = f.referee_port.to_string();
    let child = f.spawn_run(&["--targets", "rows", "--referee", &format!("127.0.0.1:{rp}")]);
    let start: Vec<_> = f.sim.robots.iter().map(|r| r.pos).collect();
    // Without a referee packet nothing moves.
    f.until("first commands", 30.0, |f| f.received.len() > 50);
    assert_eq!(f.blue_speed(), 0.0);
    f.referee = Some(proto::referee::Command::NormalStart);
    f.until("robots moved", 30.0, |f| {
        f.sim
            .robots
            .iter()
            .zip(&start)
            .any(|(r, p)| r.team == Team::Blue && (r.pos - *p).length() > 0.5)
    });
    f.referee = Some(proto::referee::Command::Halt);
    f.until("HALT stops the robots", 30.0, |f| {
        f.blue_speed() < 0.05 && f.received.last().is_some_and(|c| Field::all_stop(c, 6))
    });
    f.referee = Some(proto::referee::Command::ForceStart);
    f.until("moving again", 30.0, |f| f.blue_speed() > 0.3);
    f.vision_on = false;
    f.until("vision loss brakes", 30.0, |f| {
        f.blue_speed() < 0.05 && f.received.last().is_some_and(|c| Field::all_stop(c, 6))
    });
    f.vision_on = true;
    f.until("moving with vision back", 30.0, |f| f.blue_speed() > 0.3);
    let before = f.received.len();
    signal(&child, "TERM");
    let out = child.wait_with_output().unwrap();
    for _ in 0..20 {
        f.step();
    }
    assert!(out.status.success(), "{out:?}");
    assert!(f.received[before..].iter().any(|c| Field::all_stop(c, 6)));
    let s = f.summary();
    assert_eq!(s["robots_controlled"], 6, "{s}");
    assert!(s["vision_timeout_cycles"].as_u64().unwrap() > 0, "{s}");
    assert!(s["halt_cycles"].as_u64().unwrap() > 0, "{s}");
    assert!(s["sim_replies"].as_u64().unwrap() > 0, "{s}");
    // The referee's own commands (a stalled test thread may have let the silence fallback in).
    let mut timeline: Vec<&str> = s["referee"]["timeline"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["reason"] != "referee_silent")
        .map(|e| e["command"].as_str().unwrap())
        .collect();
    timeline.dedup();
    let want = ["HALT", "NORMAL_START", "HALT", "FORCE_START"];
    assert!(timeline.starts_with(&want), "{timeline:?}");
    let _ = std::fs::remove_file(&f.json);
}

#[test]
fn every_termination_signal_gives_stop_commands_and_the_summary() {
    // The last one speaks grSim's legacy packets, which the simulator here understands too.
    for (sig, protocol) in [("INT", "ssl-sim"), ("TERM", "ssl-sim"), ("HUP", "grsim")] {
        let mut f = Field::new(&format!("sig{sig}"));
        f.grsim = protocol == "grsim";
        let targets = f.json.with_extension("targets.json");
        std::fs::write(
            &targets,
            r#"{"0": {"x": 1.0, "y": 0.5}, "1": {"x": 1.0, "y": -0.5}}"#,
        )
        .unwrap();
        let child = f.spawn_run(&[
            "--targets",
            targets.to_str().unwrap(),
            "--referee",
            "none",
            "--protocol",
            protocol,
        ]);
        let moving = |c: &Vec<RobotCmd>| c.iter().any(|c| c.motion != Some(Motion::STOP));
        f.until("driving", 30.0, |f| f.received.iter().any(moving));
        let before = f.received.len();
        signal(&child, sig);
        let out = child.wait_with_output().unwrap();
        for _ in 0..10 {
            f.step();
        }
        assert!(out.status.success(), "SIG{sig}: {out:?}");
        let last = f.received.last().unwrap();
        assert!(Field::all_stop(last, 2), "SIG{sig}: {last:?}");
        assert!(f.received.len() > before);
        assert_eq!(f.summary()["robots_controlled"], 2, "SIG{sig}");
        let _ = std::fs::remove_file(&f.json);
        let _ = std::fs::remove_file(&targets);
    }
}

#[test]
fn require_vision_fails_naming_the_address_and_the_fixes() {
    let f = Field::new("novision");
    let child = f.spawn_run(&["--referee", "none", "--require-vision"]);
    let out = child.wait_with_output().unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(&format!("127.0.0.1:{}", f.vision_port)),
        "{err}"
    );
    assert!(err.contains("--iface") && err.contains("--vision"), "{err}");
    let s = f.summary();
    assert_eq!(s["vision_packets"], 0, "{s}");
    assert_eq!(s["warnings"].as_array().unwrap().len(), 1, "{s}");
    let _ = std::fs::remove_file(&f.json);
}

#[test]
fn closed_simulator_port_is_a_clear_error() {
    let port = free_port();
    let out = Command::new(env!("CARGO_BIN_EXE_sslplan"))
        .args(["run", "--team", "yellow", "--quiet", "--referee", "none"])
        .args(["--vision", &format!("127.0.0.1:{}", free_port())])
        .args(["--sim", &format!("127.0.0.1:{port}")])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(&format!("127.0.0.1:{port}")), "{err}");
}

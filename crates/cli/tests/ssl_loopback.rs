//! End-to-end over loopback UDP: the built-in simulator as a network peer and the AI, as
//! the two `sslplan` binaries (`sim serve` and `run`) and as library calls with faults
//! injected. Every packet goes to 127.0.0.1 or a multicast group sent through 127.0.0.1
//! with TTL 1; each test uses its own ports.

use prost::Message;
use sslplan_ssl::net;
use sslplan_ssl::peer_sim::PeerSimConfig;
use sslplan_ssl::proto;
use sslplan_ssl::runner::{self, RunConfig, RunError, Targets};
use sslplan_ssl::serve::{ServeConfig, Server};
use sslplan_world::{Division, Team};
use std::net::{Ipv4Addr, SocketAddrV4};
use std::process::Command;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::Duration;

fn serve_cfg(base: u16) -> ServeConfig {
    let mut sim = PeerSimConfig::new(Division::DivisionB);
    sim.seed = u64::from(base);
    let mut cfg = ServeConfig::new(sim);
    cfg.vision_addr = SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 2), base);
    cfg.control_port = base + 1;
    cfg.blue_port = base + 2;
    cfg.yellow_port = base + 3;
    cfg.grsim_port = None;
    cfg
}

fn run_cfg(team: Team, base: u16, referee: Option<u16>) -> RunConfig {
    let mut cfg = RunConfig::new(team);
    cfg.vision = SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 2), base);
    cfg.referee = referee.map(|p| SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 1), p));
    let port = if team == Team::Blue {
        base + 2
    } else {
        base + 3
    };
    cfg.sim = SocketAddrV4::new(Ipv4Addr::LOCALHOST, port);
    cfg
}

#[test]
fn binaries_sim_serve_and_run_rows_arrive_without_crash() {
    let exe = env!("CARGO_BIN_EXE_sslplan");
    let base = 42_110u16;
    let dir = std::env::temp_dir().join(format!("sslplan-e2e-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let serve_json = dir.join("serve.json");
    let run_json = dir.join("run.json");
    let mut serve = Command::new(exe)
        .args(["sim", "serve", "--division", "b", "--duration", "9"])
        .args(["--vision", &format!("224.5.23.2:{base}")])
        .args(["--control-port", &(base + 1).to_string()])
        .args(["--blue-port", &(base + 2).to_string()])
        .args(["--yellow-port", &(base + 3).to_string()])
        .args(["--grsim-port", "0", "--json"])
        .stdout(std::fs::File::create(&serve_json).unwrap())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(300));
    let run = Command::new(exe)
        .args([
            "run",
            "--team",
            "blue",
            "--targets",
            "rows",
            "--duration",
            "7",
            "--quiet",
        ])
        .args(["--vision", &format!("224.5.23.2:{base}")])
        .args(["--referee", "none"])
        .args(["--sim", &format!("127.0.0.1:{}", base + 2)])
        .args(["--json", run_json.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(serve.wait().unwrap().success());
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&run_json).unwrap()).unwrap();
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&serve_json).unwrap()).unwrap();
    assert_eq!(r["robots_controlled"], 6, "{r}");
    assert_eq!(r["targets_reached"], 6, "{r}");
    assert_eq!(r["bot_crashes"], 0, "{r}");
    assert_eq!(s["contacts"]["crashes"], 0, "{s}");
    assert!(r["packets_received"].as_u64().unwrap() > 100, "{r}");
    assert!(r["latency"]["count"].as_u64().unwrap() > 100, "{r}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn malformed_packets_are_counted_and_halt_stops_every_robot() {
    let base = 42_130u16;
    let ref_port = base + 9;
    let server = Server::bind(serve_cfg(base)).unwrap();
    let stop = Arc::new(AtomicBool::new(false));
    let sim_thread = {
        let stop = stop.clone();
        std::thread::spawn(move || {
            let mut server = server;
            server
                .sim
                .set_ball(sslplan_world::DVec2::new(0.0, 2.5), Default::default());
            server.run(&stop)
        })
    };
    // Faults: garbage on the vision group and the referee group, then HALT from about 0.8 s on, before anyone can arrive.
    let injector = std::thread::spawn(move || {
        let tx = net::sender(Ipv4Addr::LOCALHOST, 1).unwrap();
        let vision = SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 2), base);
        let referee = SocketAddrV4::new(Ipv4Addr::new(224, 5, 23, 1), ref_port);
        for k in 0..20u8 {
            let _ = tx.send_to(&[0xff, k, 0x13, 0x37, 0x00], vision);
            let _ = tx.send_to(&[0x0a, 0xff], referee);
            std::thread::sleep(Duration::from_millis(20));
        }
        std::thread::sleep(Duration::from_millis(400));
        let halt = proto::Referee {
            packet_timestamp: 1,
            stage: 1,
            command: proto::referee::Command::Halt as i32,
            command_counter: 1,
            command_timestamp: 1,
            ..Default::default()
        }
        .encode_to_vec();
        for _ in 0..220 {
            let _ = tx.send_to(&halt, referee);
            std::thread::sleep(Duration::from_millis(20));
        }
    });
    let mut cfg = run_cfg(Team::Blue, base, Some(ref_port));
    cfg.duration = Some(5.0);
    cfg.targets = Targets::Rows;
    let never = AtomicBool::new(false);
    let summary = runner::run(&cfg, &never, |_| {}).unwrap();
    injector.join().unwrap();
    stop.store(true, std::sync::atomic::Ordering::Relaxed);
    let serve_summary = sim_thread.join().unwrap();
    assert!(summary.packets_rejected >= 30, "{summary:?}");
    assert!(summary.halt_cycles > 100, "{summary:?}");
    // Halted half-way: robots stopped before their slots, and nothing crashed.
    assert_eq!(summary.robots_controlled, 6);
    assert!(summary.targets_reached < 6, "{summary:?}");
    assert_eq!(serve_summary.contacts.crashes, 0);
    assert_eq!(summary.control.plan_errors, 0);
}

#[test]
fn closed_simulator_port_is_a_clear_error() {
    let base = 42_150u16;
    let mut cfg = run_cfg(Team::Yellow, base, None);
    cfg.duration = Some(0.5);
    let never = AtomicBool::new(false);
    match runner::run(&cfg, &never, |_| {}) {
        Err(e @ RunError::Unreachable(_)) => {
            let msg = e.to_string();
            assert!(msg.contains(&format!("127.0.0.1:{}", base + 3)), "{msg}");
        }
        other => panic!("expected Unreachable, got {other:?}"),
    }
}

#[test]
fn grsim_legacy_commands_drive_the_robots() {
    let base = 42_170u16;
    let mut scfg = serve_cfg(base);
    scfg.grsim_port = Some(base + 4);
    scfg.sim.robots_per_team = 3;
    let server = Server::bind(scfg).unwrap();
    let stop = Arc::new(AtomicBool::new(false));
    let sim_thread = {
        let stop = stop.clone();
        std::thread::spawn(move || server.run(&stop))
    };
    let mut cfg = run_cfg(Team::Yellow, base, None);
    cfg.protocol = runner::Protocol::GrSim;
    cfg.sim = SocketAddrV4::new(Ipv4Addr::LOCALHOST, base + 4);
    cfg.duration = Some(5.0);
    let never = AtomicBool::new(false);
    let summary = runner::run(&cfg, &never, |_| {}).unwrap();
    stop.store(true, std::sync::atomic::Ordering::Relaxed);
    let serve_summary = sim_thread.join().unwrap();
    assert_eq!(summary.robots_controlled, 3, "{summary:?}");
    assert_eq!(summary.targets_reached, 3, "{summary:?}");
    assert!(serve_summary.commands_applied > 300, "{serve_summary:?}");
    assert_eq!(serve_summary.contacts.crashes, 0);
}

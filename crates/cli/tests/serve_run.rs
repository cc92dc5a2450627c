//! `sslplan sim serve` and `sslplan run`, both binaries, over loopback UDP on ephemeral
//! unicast ports. Asserts behaviour from the two summaries (where robots settled, crashes),
//! never speed: the run's duration is wall time, but what is judged is how still the robots
//! stand once they are there.

mod common;
use common::free_port;
use std::net::UdpSocket;
use std::path::PathBuf;
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

fn scratch(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("sslplan-serve-{name}-{}", std::process::id()))
}

/// `sim serve` on ephemeral ports (the blue port is returned), until signalled.
fn spawn_serve(extra: &[&str], vision: u16) -> (Child, u16) {
    let blue = free_port();
    let child = Command::new(env!("CARGO_BIN_EXE_sslplan"))
        .args(["sim", "serve", "--json", "--grsim-port", "0"])
        .args(["--vision", &format!("127.0.0.1:{vision}")])
        .args(["--blue-port", &blue.to_string()])
        .args(["--yellow-port", &free_port().to_string()])
        .args(["--control-port", &free_port().to_string()])
        .args(extra)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Bound once our own bind of its port fails.
    let t0 = Instant::now();
    while UdpSocket::bind(("127.0.0.1", blue)).is_ok() {
        assert!(t0.elapsed() < Duration::from_secs(30), "sim serve not up");
        std::thread::sleep(Duration::from_millis(20));
    }
    (child, blue)
}

fn interrupt(child: Child) -> Output {
    let ok = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
    child.wait_with_output().unwrap()
}

fn json(text: &str) -> serde_json::Value {
    serde_json::from_str(text).unwrap_or_else(|e| panic!("{e}: {text}"))
}

/// Six blue targets in the 1 m overlap of `realistic-seam`'s two cameras (split at x = 0).
const SEAM_TARGETS: &str = r#"{
    "0": {"x": 0.0, "y": -1.75}, "1": {"x": 0.2, "y": -1.05}, "2": {"x": -0.2, "y": -0.35},
    "3": {"x": 0.0, "y": 0.35}, "4": {"x": 0.2, "y": 1.05}, "5": {"x": -0.2, "y": 1.75}
}"#;

#[test]
fn robots_on_the_camera_seam_of_sim_serve_stand_still() {
    let vision = free_port();
    let (serve, blue) = spawn_serve(&["--division", "b", "--realism", "realistic-seam"], vision);
    let targets = scratch("seam-targets.json");
    let summary = scratch("seam-run.json");
    std::fs::write(&targets, SEAM_TARGETS).unwrap();
    let run = Command::new(env!("CARGO_BIN_EXE_sslplan"))
        .args(["run", "--team", "blue", "--quiet", "--referee", "none"])
        .args(["--vision", &format!("127.0.0.1:{vision}")])
        .args(["--sim", &format!("127.0.0.1:{blue}")])
        .args(["--targets", targets.to_str().unwrap()])
        .args(["--duration", "11", "--json", summary.to_str().unwrap()])
        .output()
        .unwrap();
    let served = interrupt(serve);
    assert!(run.status.success(), "{run:?}");
    assert!(served.status.success(), "{served:?}");
    let err = String::from_utf8_lossy(&served.stderr);
    assert!(err.contains("realism realistic-seam"), "{err}");
    let s = json(&std::fs::read_to_string(&summary).unwrap());
    let sim = json(&String::from_utf8_lossy(&served.stdout));
    let _ = std::fs::remove_file(&summary);
    let _ = std::fs::remove_file(&targets);
    assert_eq!(sim["contacts"]["crashes"], 0, "{sim}");
    let robots = s["per_robot"].as_array().unwrap();
    assert_eq!(robots.len(), 6, "{s}");
    for r in robots {
        // Seen over the whole window by the filter, and by both cameras of the seam.
        assert!(r["filtered_samples"].as_u64().unwrap() > 100, "{r}");
        assert_eq!(r["cameras"], 2, "{r}");
        // Issue 17's targets: spread over the last 5 s <= 5 mm, final error <= 3 cm. The
        // spread is judged on each camera's detections (its offset is not movement), which
        // a busy machine does not disturb; the filter's estimate, projected to each cycle's
        // wall-clock time, is (6.1 mm once at load 16), so it gets twice the bound here; the
        // closed-loop seam test (injected clock) holds it to 5 mm.
        assert!(r["spread_detections_m"].as_f64().unwrap() <= 0.005, "{r}");
        let spread = r["spread_filtered_m"].as_f64().unwrap();
        assert!(spread <= 0.010, "{r}");
        assert!(r["error_m"].as_f64().unwrap() <= 0.03, "{r}");
        // The reported error is the distance of the reported final position from the target.
        let (p, t) = (&r["final_pos"], &r["target"]);
        let d = (p[0].as_f64().unwrap() - t[0].as_f64().unwrap())
            .hypot(p[1].as_f64().unwrap() - t[1].as_f64().unwrap());
        assert!((d - r["error_m"].as_f64().unwrap()).abs() < 1e-9, "{r}");
    }
}

#[test]
fn sim_serve_defaults_to_the_delays_run_compensates() {
    let (serve, _) = spawn_serve(&["--division", "b", "--duration", "0.5"], free_port());
    let out = serve.wait_with_output().unwrap();
    assert!(out.status.success(), "{out:?}");
    let err = String::from_utf8_lossy(&out.stderr);
    // `realistic`: 35 ms vision + 5 ms processing, as `run`'s default 40 ms.
    assert!(
        err.contains("realism realistic: vision delay 40 ms"),
        "{err}"
    );
    assert!(err.contains("run compensates 40 ms"), "{err}");
    // Nobody drove: the kick-off formation's closest blue-yellow pair, front rows facing
    // each other across the center line, on B (9 m long) x = -+(0.8 + (4.5 - 2.2) / 3).
    let sim = json(&String::from_utf8_lossy(&out.stdout));
    let want = 2.0 * (0.8 + 2.3 / 3.0);
    let closest = sim["closest_teams_m"].as_f64().unwrap();
    assert!((closest - want).abs() < 1e-9, "{closest} {want}");
}

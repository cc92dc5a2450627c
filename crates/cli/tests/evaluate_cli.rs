//! `sslplan evaluate` end to end: scenario files in, table, JSON, trace and figures out;
//! bad files rejected with file, place and problem before anything runs.

use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sslplan"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sslplan-eval-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn a_scenario_file_runs_and_writes_json_trace_and_figures() {
    let d = tmp("ok");
    let file = write(
        &d,
        "s.json",
        r#"{"field":"division_b","robots":[{"id":0,"start":[-2,0],"dest":[2,0.5]}],
            "opponents":[{"pos":[0,0.2],"vel":[0,0.3]}],"ball":{"pos":[1,-1],"vel":[0,0]},
            "time_limit_s":15}"#,
    );
    let (json, trace, figs) = (d.join("out.json"), d.join("trace.jsonl"), d.join("figs"));
    let out = bin()
        .args(["evaluate", "--quiet", "--threads", "2", "--scenario"])
        .arg(&file)
        .arg("--json")
        .arg(&json)
        .arg("--trace")
        .arg(&trace)
        .arg("--figures")
        .arg(&figs)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("reached"), "{stdout}");
    assert!(stdout.contains("paper"), "{stdout}");

    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    for key in [
        "scenario",
        "runs",
        "reached",
        "reach_time_s",
        "planning_ms",
        "collisions",
        "defense_area_entries",
        "trajectories_per_call",
        "wall_clock_s",
    ] {
        assert!(v.get(key).is_some(), "summary lacks {key}: {v}");
    }
    for key in ["avg", "avg_of_run_max", "p99", "max"] {
        assert!(v["planning_ms"][key].is_number(), "planning_ms.{key}");
    }
    assert!(v["collisions"]["contacts"].is_number());
    assert!(v["collisions"]["bot_crashes"].is_number());
    assert_eq!(v["runs"], 1);

    // The trace: one line at the start and one per tick; when the robot reached, the last
    // tick is the reach time of the summary (the run ends there).
    let text = std::fs::read_to_string(&trace).unwrap();
    let lines: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert!(lines.len() > 10);
    assert_eq!(lines[0]["t"], 0.0);
    assert_eq!(lines[0]["robots"][0]["team"], "own");
    assert_eq!(lines[0]["robots"][1]["team"], "opponent");
    assert_eq!(lines[0]["robots"][0]["pos"][0], -2.0);
    if v["reached"] == 1 {
        let t_end = lines.last().unwrap()["t"].as_f64().unwrap();
        let reach = v["reach_time_s"]["max"].as_f64().unwrap();
        assert!((t_end - reach).abs() < 1e-9, "{t_end} vs {reach}");
    }

    for f in [
        "fig2_intermediate_destinations.png",
        "fig3_planning_call.png",
        "fig4_random_constellation.png",
        "fig5_wall.png",
    ] {
        let bytes = std::fs::read(figs.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(bytes.len() > 10_000, "{f} is nearly empty");
        assert!(bytes.starts_with(b"\x89PNG"), "{f} is no PNG");
    }
    let _ = std::fs::remove_dir_all(&d);
}

fn rejected(name: &str, text: &str) -> String {
    let d = tmp(name);
    let file = write(&d, &format!("{name}.json"), text);
    let json = d.join("never.json");
    let out = bin()
        .args(["evaluate", "--quiet", "--scenario"])
        .arg(&file)
        .arg("--json")
        .arg(&json)
        .output()
        .unwrap();
    assert!(!out.status.success(), "{name} was accepted");
    assert!(!json.exists(), "{name}: something ran");
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(
        stderr.contains(&format!("{name}.json")),
        "error does not name the file: {stderr}"
    );
    let _ = std::fs::remove_dir_all(&d);
    stderr
}

#[test]
fn bad_scenario_files_are_rejected_with_file_place_and_problem() {
    let e = rejected(
        "malformed",
        "{\"robots\": [\n  {\"start\": [0, 0], \"dest\": [1, 1]},\n",
    );
    assert!(e.contains("line 3"), "{e}");
    let e = rejected(
        "typo",
        "{\"robots\": [{\"start\": [0, 0], \"dets\": [1, 1]}]}",
    );
    assert!(e.contains("dets"), "{e}");
    let e = rejected(
        "outside",
        r#"{"robots": [{"start": [0, 0], "dest": [9, 0]}]}"#,
    );
    assert!(e.contains("robots[0].dest") && e.contains("outside"), "{e}");
    // One clear line: the place is said once, not repeated by the error's cause chain.
    assert_eq!(e.matches("robots[0].dest").count(), 1, "{e}");
    assert_eq!(e.trim().lines().count(), 1, "{e}");
    let e = rejected(
        "overlap",
        r#"{"robots": [{"start": [0, 0], "dest": [1, 0]}], "opponents": [{"pos": [0.05, 0]}]}"#,
    );
    assert!(e.contains("opponents[0].pos"), "{e}");
    let e = rejected("norobot", r#"{"robots": []}"#);
    assert!(e.contains("robots"), "{e}");
}

#[test]
fn a_missing_file_and_bad_options_are_errors() {
    let out = bin()
        .args(["evaluate", "--quiet", "--scenario", "/nonexistent/x.json"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("/nonexistent/x.json"));
    let out = bin()
        .args(["evaluate", "--quiet", "--scenario", "wall", "--runs", "0"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--runs"));
}

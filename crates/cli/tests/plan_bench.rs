//! `sslplan bench plan` runs its workloads with both planners and reports the figures (no
//! assertions on time): a small workload, one scenario file.

use std::process::Command;

#[test]
fn bench_plan_json_has_both_planners_and_same_paths() {
    let dir = std::env::temp_dir().join(format!("sslplan-plan-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let repo = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    std::fs::copy(
        format!("{repo}/scenarios/blocked_destination_leaves.json"),
        dir.join("leaves.json"),
    )
    .unwrap();
    std::fs::write(dir.join("notes.txt"), "not a scenario").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_sslplan"))
        .args([
            "bench",
            "plan",
            "--json",
            "--random-runs",
            "1",
            "--rows-runs",
            "0",
        ])
        .arg("--scenarios")
        .arg(&dir)
        .output()
        .unwrap();
    std::fs::remove_dir_all(&dir).ok();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["clock"], "thread-cpu");
    let w = v["workloads"].as_array().unwrap();
    let names: Vec<_> = w.iter().map(|w| w["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["random", "leaves"]);
    for w in w.iter().chain(std::iter::once(&v["hard_cases"])) {
        assert_eq!(w["runs"], 1);
        assert_eq!(w["same_paths"], 1, "{w}");
        for planner in ["baseline", "current"] {
            let f = &w[planner];
            let calls = f["calls"].as_u64().unwrap();
            assert!(calls > 10, "{w}");
            assert_eq!(f["calls"], w["baseline"]["calls"]);
            let (avg, max) = (f["avg_ms"].as_f64().unwrap(), f["max_ms"].as_f64().unwrap());
            assert!(avg > 0.0 && max >= avg, "{w}");
            assert!(f["p99_ms"].as_f64().unwrap() <= max, "{w}");
            assert!(f["trajectories_per_call"].as_f64().unwrap() >= 1.0, "{w}");
        }
    }
}

#[test]
fn bench_plan_names_a_missing_scenario_directory() {
    let out = Command::new(env!("CARGO_BIN_EXE_sslplan"))
        .args(["bench", "plan", "--scenarios", "/nonexistent/sslplan-dir"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("/nonexistent/sslplan-dir"), "{err}");
}

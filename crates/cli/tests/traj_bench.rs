//! `sslplan bench traj` runs and reports its figures (no assertions on time).

use std::process::Command;

#[test]
fn bench_traj_json_has_the_figures() {
    let out = Command::new(env!("CARGO_BIN_EXE_sslplan"))
        .args([
            "bench", "traj", "--json", "--count", "2000", "--reps", "1", "--seed", "7",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "ns_per_1d",
        "ns_per_2d",
        "ns_per_2d_batched",
        "ns_per_sample",
        "ns_per_composition",
        "ns_per_2d_bisection",
        "trajectories_per_second",
    ] {
        assert!(
            v[key].as_f64().is_some_and(|x| x > 0.0),
            "{key}: {}",
            v[key]
        );
    }
    assert_eq!(v["count"], 2000);
    assert_eq!(v["seed"], 7);
    // The accuracy figures are deterministic: synchronized, never slower than bisection.
    assert!(v["max_sync_error_s"].as_f64().unwrap() <= 1e-6);
    assert!(v["max_excess_over_bisection_s"].as_f64().unwrap() <= 1e-6);
    // The batched path gives the single calls' trajectories, bit for bit.
    assert_eq!(v["batched_mismatches"], 0);
}

#[test]
fn bench_rejects_zero_count() {
    let out = Command::new(env!("CARGO_BIN_EXE_sslplan"))
        .args(["bench", "traj", "--count", "0"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--count"));
}

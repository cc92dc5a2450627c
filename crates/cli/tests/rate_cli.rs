//! `sslplan rate` end to end: formats, heatmap files, errors that name file and place.

use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sslplan"))
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sslplan-rate-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn example() -> PathBuf {
    repo().join("examples/situations/attack.json")
}

const KEYS: [&str; 7] = [
    "p_angle",
    "p_dist_goal",
    "p_dist_pass",
    "p_pass",
    "p_goal",
    "s_rgoal",
    "s_pass",
];

#[test]
fn rates_targets_in_order_and_picks_a_best_target() {
    let dir = scratch("targets");
    let targets = dir.join("t.json");
    std::fs::write(&targets, "[[4.1, 1.7], [-3, 2], [0, 0]]").unwrap();
    let out = bin()
        .args(["rate", "--situation"])
        .arg(example())
        .arg("--targets")
        .arg(&targets)
        .args(["--json", "-"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let points = v["points"].as_array().unwrap();
    assert_eq!(points.len(), 3);
    let want = [[4.1, 1.7], [-3.0, 2.0], [0.0, 0.0]];
    for (p, w) in points.iter().zip(want) {
        assert_eq!(p["pos"][0].as_f64().unwrap(), w[0]);
        assert_eq!(p["pos"][1].as_f64().unwrap(), w[1]);
        for key in KEYS {
            let x = p[key].as_f64().unwrap();
            assert!((0.0..=1.0).contains(&x), "{key} = {x}");
        }
        // equation (13), recomputed from the printed probabilities
        let s_pass = p["p_pass"].as_f64().unwrap() * p["p_dist_pass"].as_f64().unwrap();
        assert!((p["s_pass"].as_f64().unwrap() - s_pass).abs() < 1e-12);
    }
    let best = &v["best"];
    assert!(best["robot_id"].as_u64().is_some());
    let strategy = best["strategy"].as_str().unwrap();
    assert!(strategy == "redirect_goal" || strategy == "pass");
    assert_eq!(best["pos"].as_array().unwrap().len(), 2);
}

#[test]
fn grid_json_and_heatmaps() {
    let dir = scratch("grid");
    let json = dir.join("out.json");
    let hm = dir.join("hm");
    let out = bin()
        .args(["rate", "--situation"])
        .arg(example())
        .args(["--grid", "0.5", "--json"])
        .arg(&json)
        .arg("--heatmap")
        .arg(&hm)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    let points = v["points"].as_array().unwrap();
    // 12 x 9 m at 0.5 m: 24 x 18 cells, row by row from the lower left
    assert_eq!(points.len(), 24 * 18);
    assert_eq!(points[0]["pos"][0].as_f64().unwrap(), -5.75);
    assert_eq!(points[0]["pos"][1].as_f64().unwrap(), -4.25);
    assert_eq!(points[1]["pos"][0].as_f64().unwrap(), -5.25);
    for score in KEYS {
        let png = std::fs::read(hm.join(format!("heatmap_{score}.png"))).unwrap();
        assert!(png.starts_with(b"\x89PNG"), "{score}");
    }
    let csv = std::fs::read_to_string(hm.join("heatmap_values.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 24 * 18);
    assert!(csv.starts_with("x,y,p_angle,"));
}

fn fails_with(tag: &str, situation: &str, targets: Option<&str>, needles: &[&str]) {
    let dir = scratch(tag);
    let s = dir.join("situation.json");
    std::fs::write(&s, situation).unwrap();
    let json = dir.join("out.json");
    let mut cmd = bin();
    cmd.args(["rate", "--situation"])
        .arg(&s)
        .arg("--json")
        .arg(&json);
    if let Some(t) = targets {
        let tp = dir.join("targets.json");
        std::fs::write(&tp, t).unwrap();
        cmd.arg("--targets").arg(tp);
    }
    let out = cmd.output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    for n in needles {
        assert!(err.contains(n), "{n:?} not in {err}");
    }
    assert!(!json.exists(), "nothing is rated on bad input");
}

#[test]
fn bad_input_names_file_and_place() {
    // malformed JSON: file, line and column
    fails_with(
        "syntax",
        "{\"field\":\"division_a\",\n\"origin\":[0,0],,}",
        None,
        &["situation.json:2:", "invalid situation"],
    );
    // unknown params key
    fails_with(
        "key",
        r#"{"field":"division_a","origin":[0,0],"params":{"alpha_max":90}}"#,
        None,
        &["situation.json:1:", "alpha_max"],
    );
    // position in millimetres
    fails_with(
        "mm",
        r#"{"field":"division_a","origin":[0,0],"opponents":[{"pos":[1500,200]}]}"#,
        None,
        &["situation.json", "opponents[0].pos", "outside the field"],
    );
    // a parameter out of range
    fails_with(
        "param",
        r#"{"field":"division_b","origin":[0,0],"params":{"d_max_pass":-1}}"#,
        None,
        &["situation.json", "params.d_max_pass"],
    );
    // bad targets file
    fails_with(
        "targets",
        r#"{"field":"division_a","origin":[0,0]}"#,
        Some("[[1,2],[3]]"),
        &["targets.json:1:", "invalid targets"],
    );
}

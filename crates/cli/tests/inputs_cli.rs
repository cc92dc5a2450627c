//! Absurd and wrong inputs through the built binary: rejected before any work with one clear
//! message that names the place once and prints numbers compactly; the evaluation table's
//! targets are judged on the CPU-time figures.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sslplan"))
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sslplan-in-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn attack() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/situations/attack.json")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The longest run of digits in `s`.
fn longest_digits(s: &str) -> usize {
    s.split(|c: char| !c.is_ascii_digit())
        .map(str::len)
        .max()
        .unwrap_or(0)
}

/// Runs `sslplan args...`, expects exit 1 with one line on stderr containing every needle,
/// no number longer than 12 digits, nothing on stdout.
fn rejects(args: &[&str], needles: &[&str]) -> String {
    let out = bin().args(args).output().unwrap();
    let e = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{args:?} was accepted: {e}");
    assert!(out.stdout.is_empty(), "{args:?}: work was done");
    assert_eq!(e.trim().lines().count(), 1, "{e}");
    for n in needles {
        assert!(e.contains(n), "{n:?} not in {e}");
    }
    assert!(longest_digits(&e) <= 12, "a long number in {e}");
    e
}

#[test]
fn absurd_scenario_values_are_rejected_with_the_place() {
    let d = scratch("scenario");
    let cases = [
        (
            r#"{"robots":[{"start":[-2,0],"start_vel":[1e6,0],"dest":[2,0]}]}"#,
            "robots[0].start_vel",
        ),
        (
            r#"{"robots":[{"start":[-2,0],"start_vel":[1000,0],"dest":[2,0]}]}"#,
            "robots[0].start_vel",
        ),
        (
            r#"{"robots":[{"start":[-2,0],"dest":[2,0]}],"opponents":[{"pos":[0,1],"vel":[0,1e308]}]}"#,
            "opponents[0].vel",
        ),
        (
            r#"{"robots":[{"start":[-2,0],"dest":[2,0],"vmax":1e308}]}"#,
            "robots[0].vmax",
        ),
        (
            r#"{"robots":[{"start":[-2,0],"dest":[2,0],"amax":500}]}"#,
            "robots[0].amax",
        ),
        (
            r#"{"robots":[{"start":[-2,0],"dest":[2,0]}],"ball":{"pos":[0,0],"vel":[300,0]}}"#,
            "ball.vel",
        ),
        (
            r#"{"field":{"length":1e308,"width":9,"defense_area_depth":1.8,"defense_area_width":3.6,"goal_width":1.8},"robots":[{"start":[-2,0],"dest":[2,0]}]}"#,
            "field.length",
        ),
        (
            r#"{"robots":[{"start":[-2,0],"dest":[2,0]}],"time_limit_s":1e308}"#,
            "time_limit_s",
        ),
        (
            r#"{"field":{"length":-1e308,"width":9,"defense_area_depth":1.8,"defense_area_width":3.6,"goal_width":1.8},"robots":[{"start":[-2,0],"dest":[2,0]}]}"#,
            "-1e308",
        ),
    ];
    for (i, (text, place)) in cases.iter().enumerate() {
        let f = d.join(format!("s{i}.json"));
        std::fs::write(&f, text).unwrap();
        let path = f.to_str().unwrap();
        let e = rejects(&["evaluate", "--quiet", "--scenario", path], &[place, path]);
        assert_eq!(e.matches(place).count(), 1, "{e}");
    }
    // A plausible fast start is accepted: the bound is not in the way of real robots.
    let f = d.join("ok.json");
    std::fs::write(
        &f,
        r#"{"robots":[{"start":[-2,0],"start_vel":[4,0],"dest":[2,0]}],"time_limit_s":5}"#,
    )
    .unwrap();
    let out = bin()
        .args(["evaluate", "--quiet", "--scenario"])
        .arg(&f)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
}

#[test]
fn absurd_flags_are_rejected_before_any_run() {
    let base = ["evaluate", "--quiet", "--scenario", "wall"];
    for (flag, value) in [
        ("--noise-pos", "1e300"),
        ("--noise-pos", "-1"),
        ("--noise-vel", "1e9"),
        ("--time-limit", "1e308"),
        ("--time-limit", "0"),
        ("--opponent-acc", "1e9"),
        ("--opponent-horizon", "1e6"),
        ("--opponent-moving-horizon", "inf"),
        ("--opponent-speed-margin", "100"),
        ("--own-margin", "NaN"),
        ("--threads", "100000"),
    ] {
        let mut args = base.to_vec();
        let arg = format!("{flag}={value}");
        args.push(&arg);
        rejects(&args, &[flag]);
    }
}

#[test]
fn run_rejects_absurd_priorities_and_view_rates_before_binding() {
    let base = [
        "run",
        "--team",
        "blue",
        "--referee",
        "none",
        "--duration",
        "1",
    ];
    for (flag, value, says) in [
        ("--realtime", "0", "1..=99"),
        ("--realtime", "100", "1..=99"),
        ("--realtime", "-5", "1..=99"),
        ("--view-rate", "0", "1..=60"),
        ("--view-rate", "1e300", "1..=60"),
        ("--view-rate", "NaN", "1..=60"),
    ] {
        let mut args = base.to_vec();
        let arg = format!("{flag}={value}");
        args.push(&arg);
        rejects(&args, &[flag, says]);
    }
}

#[test]
fn sim_serve_rejects_absurd_noise_before_binding() {
    rejects(&["sim", "serve", "--noise", "1e308"], &["--noise", "1e308"]);
    rejects(&["sim", "serve", "--noise", "2"], &["--noise", "0.1"]);
    rejects(
        &["sim", "serve", "--duration=-1e308"],
        &["--duration", "-1e308"],
    );
}

#[test]
fn rate_rejects_targets_outside_the_field_and_says_each_place_once() {
    let d = scratch("rate");
    let targets = |name: &str, text: &str| {
        let p = d.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let json = d.join("out.json");
    let outside = targets("outside.json", "[[1, 1], [-100, 0]]");
    let s = attack();
    let s = s.to_str().unwrap();
    let out_path = json.to_str().unwrap();
    let e = rejects(
        &[
            "rate",
            "--situation",
            s,
            "--targets",
            &outside,
            "--json",
            out_path,
        ],
        &["targets[1]", "outside", "outside.json"],
    );
    assert!(!e.contains("targets[0]"), "{e}");
    assert!(!json.exists(), "rated although a target is outside");
    let far = targets("far.json", "[[1e308, 0]]");
    rejects(
        &["rate", "--situation", s, "--targets", &far, "--json", "-"],
        &["targets[0]", "1e308"],
    );
    // The place of a malformed file is said once: file:line:column, not again in words.
    let bad = targets("tg.json", "[1,");
    let e = rejects(
        &["rate", "--situation", s, "--targets", &bad, "--json", "-"],
        &["tg.json:1:2:"],
    );
    assert!(!e.contains("at line"), "{e}");
    rejects(
        &["rate", "--situation", s, "--grid", "1e308"],
        &["--grid", "1e308"],
    );
    // Inside the field: rated.
    let inside = targets("inside.json", "[[1, 1], [-6.2, 4.7]]");
    let out = bin()
        .args([
            "rate",
            "--situation",
            s,
            "--targets",
            &inside,
            "--json",
            "-",
        ])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["points"].as_array().unwrap().len(), 2);
}

#[test]
fn traj_prints_absurd_numbers_compactly() {
    let mut child = bin()
        .arg("traj")
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    use std::io::Write;
    child
        .stdin
        .take()
        .unwrap()
        .write_all(b"{\"s0\":[0,0],\"s1\":[1,1],\"vmax\":1e308,\"amax\":3}\n")
        .unwrap();
    let out = child.wait_with_output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("got 1e308"), "{text}");
}

/// The target column of the table says met or MISSED for each row with a target, judged on
/// the CPU-time figure of the JSON summary (checked here independently).
#[test]
fn table_targets_are_judged_on_cpu_time() {
    let d = scratch("table");
    let json = d.join("wall.json");
    let out = bin()
        .args(["evaluate", "--quiet", "--scenario", "wall", "--json"])
        .arg(&json)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    let table = String::from_utf8_lossy(&out.stdout);
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let cpu_avg = v["planning_cpu_ms"]["avg"].as_f64().unwrap();
    let row = table
        .lines()
        .find(|l| l.starts_with("planning per call: avg"))
        .unwrap();
    let want = if cpu_avg <= 0.3 { "met" } else { "MISSED" };
    assert!(
        row.ends_with(&format!("CPU <= 0.3: {want}")),
        "{row} (CPU avg {cpu_avg})"
    );
    // Both clock and CPU figures are shown.
    assert!(row.contains(&format!("{cpu_avg:.4}")), "{row}");
}

//! End-to-end tests of `sslplan traj`: the binary with JSON lines on stdin.

use serde_json::Value;
use std::io::Write;
use std::process::{Command, Stdio};

/// Runs `sslplan traj` on `input`, returns (exit code, output lines as JSON).
fn run_bytes(input: &[u8]) -> (i32, Vec<Value>) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_sslplan"))
        .arg("traj")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start sslplan");
    child.stdin.take().unwrap().write_all(input).unwrap();
    let out = child.wait_with_output().unwrap();
    let text = String::from_utf8(out.stdout).expect("UTF-8 output");
    let lines = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("bad JSON line {l:?}: {e}")))
        .collect();
    (out.status.code().unwrap_or(-1), lines)
}

fn run(input: &str) -> (i32, Vec<Value>) {
    run_bytes(input.as_bytes())
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn pair(v: &Value) -> [f64; 2] {
    [num(&v[0]), num(&v[1])]
}

#[test]
fn two_d_request_answers_with_samples() {
    let (code, out) = run(
        r#"{"kind":"2d","s0":[1,-2],"v0":[0.5,1],"s1":[-3,2.5],"vmax":3,"amax":3,"t":[-1,0,0.4,100]}"#,
    );
    assert_eq!(code, 0);
    assert_eq!(out.len(), 1);
    let r = &out[0];
    let total = num(&r["total_time"]);
    // 4.5 m along y at vmax 3 m/s alone takes more than 1.5 s.
    assert!(total > 1.5 && total < 10.0, "{total}");
    let alpha = num(&r["alpha"]);
    assert!((0.0..=std::f64::consts::FRAC_PI_2).contains(&alpha));
    let samples = r["samples"].as_array().unwrap();
    assert_eq!(samples.len(), 4);
    // Before the start: the start state.
    assert_eq!(num(&samples[0]["t"]), -1.0);
    assert_eq!(pair(&samples[0]["pos"]), [1.0, -2.0]);
    assert_eq!(pair(&samples[1]["vel"]), [0.5, 1.0]);
    // Inside: |a| = amax in the plane (both axes accelerate at their share).
    let a = pair(&samples[2]["acc"]);
    assert!(
        ((a[0] * a[0] + a[1] * a[1]).sqrt() - 3.0).abs() < 1e-9,
        "{a:?}"
    );
    // After the end: the target at rest.
    assert_eq!(pair(&samples[3]["pos"]), [-3.0, 2.5]);
    assert_eq!(pair(&samples[3]["vel"]), [0.0, 0.0]);
    assert_eq!(pair(&samples[3]["acc"]), [0.0, 0.0]);
}

#[test]
fn kind_defaults_to_2d_and_v0_to_zero() {
    let (code, out) = run(r#"{"s0":[0,0],"s1":[3,4],"vmax":2,"amax":1}"#);
    assert_eq!(code, 0);
    let r = &out[0];
    // From rest the limits split along the direction: tan alpha = 4 / 3.
    assert!((num(&r["alpha"]) - (4.0f64).atan2(3.0)).abs() < 1e-9);
    // 5 m, vmax 2, amax 1: accelerate 2 s (2 m), cruise 0.5 s (1 m), brake 2 s (2 m).
    assert!((num(&r["total_time"]) - 4.5).abs() < 1e-9);
    assert_eq!(r["samples"].as_array().unwrap().len(), 0);
}

#[test]
fn one_d_and_orientation_use_numbers() {
    let input = concat!(
        r#"{"kind":"1d","s0":0,"v0":0,"s1":1,"vmax":3,"amax":1,"t":[1]}"#,
        "\n",
        r#"{"kind":"orientation","s0":3,"v0":0,"s1":-3,"vmax":10,"amax":1,"t":[0,100]}"#,
        "\n"
    );
    let (code, out) = run(input);
    assert_eq!(code, 0);
    assert_eq!(out.len(), 2);
    // 1 m triangle at 1 m/s^2: 2 s; at t = 1 the peak, 0.5 m at 1 m/s.
    assert!((num(&out[0]["total_time"]) - 2.0).abs() < 1e-12);
    assert!(out[0].get("alpha").is_none());
    let s = &out[0]["samples"][0];
    assert!((num(&s["pos"]) - 0.5).abs() < 1e-12 && (num(&s["vel"]) - 1.0).abs() < 1e-12);
    // The short way from 3 to -3 rad is 2 pi - 6 rad forwards, through pi.
    let turn = 2.0 * std::f64::consts::PI - 6.0;
    assert!((num(&out[1]["total_time"]) - 2.0 * turn.sqrt()).abs() < 1e-12);
    let end = num(&out[1]["samples"][1]["pos"]);
    assert!((end - -3.0).abs() < 1e-12, "{end}");
}

#[test]
fn bad_lines_get_errors_and_the_rest_goes_on() {
    let input = [
        r#"{"s0":[0,0],"s1":[1,1],"vmax":3,"amax":3}"#,
        "this is not json",
        r#"{"s0":[0,0],"s1":[1,1],"vmax":-3,"amax":3}"#,
        r#"{"s0":[0,0],"s1":[1],"vmax":3,"amax":3}"#,
        r#"{"kind":"3d","s0":[0,0],"s1":[1,1],"vmax":3,"amax":3}"#,
        r#"{"kind":"1d","s0":[0,0],"s1":1,"vmax":3,"amax":3}"#,
        r#"{"s0":[0,0],"s1":[1,1],"vmax":3}"#,
        r#"{"s0":[0,0],"s1":[1,1],"vmax":3,"amax":3,"speed":1}"#,
        r#"{"s0":[0,0],"s1":[1e300,1],"vmax":3,"amax":3}"#,
        "",
        r#"{"s0":[0,0],"s1":[2,0],"vmax":3,"amax":3}"#,
    ]
    .join("\n");
    let (code, out) = run(&input);
    assert_eq!(code, 0);
    // The blank line is skipped; every other line gets exactly one answer, in order.
    assert_eq!(out.len(), 10);
    assert!(out[0].get("total_time").is_some());
    let err = |i: usize| {
        out[i]["error"]
            .as_str()
            .unwrap_or_else(|| panic!("{}", out[i]))
            .to_owned()
    };
    assert!(err(1).contains("invalid request"), "{}", err(1));
    assert!(err(2).contains("vmax"), "{}", err(2));
    assert!(err(3).contains("s1"), "{}", err(3));
    assert!(err(4).contains("3d"), "{}", err(4));
    assert!(err(5).contains("s0 must be a number"), "{}", err(5));
    assert!(err(6).contains("amax"), "{}", err(6));
    assert!(err(7).contains("speed"), "{}", err(7));
    assert!(err(8).contains("s1.x"), "{}", err(8));
    // 2 m from rest at 3 m/s^2 (triangle): 2 sqrt(2 / 3) s.
    assert!((num(&out[9]["total_time"]) - 2.0 * (2.0f64 / 3.0).sqrt()).abs() < 1e-12);
}

#[test]
fn empty_input_gives_no_output_and_success() {
    let (code, out) = run("");
    assert_eq!(code, 0);
    assert!(out.is_empty());
    let (code, out) = run("\n\n  \n");
    assert_eq!(code, 0);
    assert!(out.is_empty());
}

#[test]
fn invalid_utf8_is_an_error_line() {
    let (code, out) = run_bytes(b"\xff\xfe\n{\"s0\":[0,0],\"s1\":[1,0],\"vmax\":1,\"amax\":1}\n");
    assert_eq!(code, 0);
    assert_eq!(out.len(), 2);
    assert!(out[0]["error"].as_str().unwrap().contains("UTF-8"));
    assert!(out[1].get("total_time").is_some());
}

#[test]
fn last_line_without_newline_is_answered() {
    let (code, out) = run(r#"{"kind":"1d","s0":0,"s1":0,"vmax":1,"amax":1}"#);
    assert_eq!(code, 0);
    assert_eq!(num(&out[0]["total_time"]), 0.0);
}

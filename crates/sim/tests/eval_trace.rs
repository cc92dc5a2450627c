//! The evaluation: a short `random` run set, and the trace checked against the summary by an
//! independent reading of the executed motion.

use sslplan_sim::eval::{evaluate, Evaluation};
use sslplan_sim::scenario;
use sslplan_sim::SimConfig;

struct Robot {
    id: u64,
    own: bool,
    pos: (f64, f64),
    vel: (f64, f64),
}

fn parse_tick(line: &str) -> (u64, f64, Vec<Robot>) {
    let v: serde_json::Value = serde_json::from_str(line).expect("trace line is JSON");
    let run = v["run"].as_u64().unwrap();
    let t = v["t"].as_f64().unwrap();
    let pair = |a: &serde_json::Value| (a[0].as_f64().unwrap(), a[1].as_f64().unwrap());
    let robots = v["robots"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| Robot {
            id: r["id"].as_u64().unwrap(),
            own: match r["team"].as_str().unwrap() {
                "own" => true,
                "opponent" => false,
                other => panic!("team {other}"),
            },
            pos: pair(&r["pos"]),
            vel: pair(&r["vel"]),
        })
        .collect();
    assert!(v["ball"]["pos"].is_array());
    (run, t, robots)
}

#[test]
fn trace_agrees_with_summary() {
    let make = |seed: u64| scenario::random(seed);
    let ev = Evaluation {
        name: "random".into(),
        scenario: &make,
        runs: 3,
        seed: 0,
        config: SimConfig::default(),
    };
    let mut buf: Vec<u8> = Vec::new();
    let (summary, results) = evaluate(&ev, 1, Some(&mut buf), &|| {}).unwrap();
    let text = String::from_utf8(buf).unwrap();
    let dest = (-0.25, 4.25);
    // Per run, from the trace alone: reach time of robot 0, contacts (starts of an overlap of
    // robot 0 with another robot), crashes (relative speed above 1.5 m/s at the start), and
    // entries of robot 0's body into our defense area (x < -4.2, |y| < 1.8).
    let mut reach = [None; 3];
    let mut contacts = [0u32; 3];
    let mut crashes = [0u32; 3];
    let mut entries = [0u32; 3];
    let mut ticks = [0usize; 3];
    let mut last_t = [0.0f64; 3];
    let mut touching = vec![vec![false; 32]; 3];
    let mut inside = [false; 3];
    let mut exits = [0u32; 3];
    let mut out = [false; 3];
    for line in text.lines() {
        let (run, t, robots) = parse_tick(line);
        let run = run as usize;
        ticks[run] += 1;
        assert!(t >= last_t[run]);
        last_t[run] = t;
        assert_eq!(robots.len(), 32);
        let r0 = &robots[0];
        assert!(r0.own && r0.id == 0);
        let d = ((r0.pos.0 - dest.0).powi(2) + (r0.pos.1 - dest.1).powi(2)).sqrt();
        let v = (r0.vel.0.powi(2) + r0.vel.1.powi(2)).sqrt();
        if reach[run].is_none() && d < 0.05 && v < 0.1 {
            reach[run] = Some(t);
        }
        for (k, o) in robots.iter().enumerate().skip(1) {
            let gap = ((r0.pos.0 - o.pos.0).powi(2) + (r0.pos.1 - o.pos.1).powi(2)).sqrt();
            let now = gap < 0.18;
            if now && !touching[run][k] {
                contacts[run] += 1;
                let rel = ((r0.vel.0 - o.vel.0).powi(2) + (r0.vel.1 - o.vel.1).powi(2)).sqrt();
                if rel > 1.5 {
                    crashes[run] += 1;
                }
            }
            touching[run][k] = now;
        }
        // Distance from robot 0's center to the defense area rectangle (extended behind the
        // goal line to the boundary wall at x = -6.3).
        let dx = (-6.3 - r0.pos.0).max(r0.pos.0 - (-4.2)).max(0.0);
        let dy = (r0.pos.1.abs() - 1.8).max(0.0);
        let now = (dx * dx + dy * dy).sqrt() < 0.09;
        if now && !inside[run] {
            entries[run] += 1;
        }
        inside[run] = now;
        let now = r0.pos.0.abs() > 6.0 || r0.pos.1.abs() > 4.5;
        if now && !out[run] {
            exits[run] += 1;
        }
        out[run] = now;
    }
    for run in 0..3 {
        let r = &results[run];
        assert_eq!(reach[run], r.reach_times[0], "run {run}");
        assert_eq!(contacts[run], r.events.contacts, "run {run}");
        assert_eq!(crashes[run], r.events.bot_crashes, "run {run}");
        assert_eq!(entries[run], r.events.defense_area_entries, "run {run}");
        assert_eq!(exits[run], r.events.field_exits, "run {run}");
        // One line at the start and one per tick.
        assert_eq!(ticks[run], r.paths[0].len());
        assert!((last_t[run] - r.end_time).abs() < 1e-9);
        assert_eq!(summary.per_run[run].reach_time_s, reach[run]);
    }
    assert_eq!(
        summary.collisions.contacts,
        contacts.iter().map(|&c| c as u64).sum::<u64>()
    );
    let reached: Vec<f64> = reach.iter().flatten().copied().collect();
    assert_eq!(summary.reached, reached.len());
    if let Some(m) = summary.reach_time_s {
        let avg = reached.iter().sum::<f64>() / reached.len() as f64;
        assert!((m.avg - avg).abs() < 1e-12);
    }
    assert_eq!(
        summary.calls as usize,
        results
            .iter()
            .map(|r| r.calls.planning_ms.len())
            .sum::<usize>()
    );
}

#[test]
fn short_random_evaluation_reaches_every_destination_without_contacts() {
    let make = |seed: u64| scenario::random(seed);
    let ev = Evaluation {
        name: "random".into(),
        scenario: &make,
        runs: 20,
        seed: 1000,
        config: SimConfig::default(),
    };
    let (s, _) = evaluate(&ev, 2, None, &|| {}).unwrap();
    let bad: Vec<_> = s
        .per_run
        .iter()
        .filter(|r| !r.reached || r.contacts > 0 || r.defense_area_entries > 0)
        .collect();
    assert!(bad.is_empty(), "runs that failed: {bad:#?}");
    assert_eq!(s.reached, 20);
    assert_eq!(s.collisions.contacts, 0);
    assert_eq!(s.stalled, 0);
}

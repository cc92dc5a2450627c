//! The trace format, version 3: what `sslplan view` needs is there and agrees with the
//! motion; version 1 and 2 traces still load; bad lines are errors naming the line.

use sslplan_sim::eval::{evaluate, Evaluation};
use sslplan_sim::scenario;
use sslplan_sim::trace::{read_trace, TraceError, TRACE_VERSION, TRAJ_SAMPLE_DT};
use sslplan_sim::SimConfig;

#[test]
fn version_3_lines_carry_field_plans_events_and_obstacles() {
    let make = |seed: u64| {
        let mut s = scenario::rows(seed, 4);
        s.time_limit_s = 1.0;
        s
    };
    let ev = Evaluation {
        name: "rows".into(),
        scenario: &make,
        runs: 1,
        seed: 0,
        config: SimConfig::default(),
    };
    let mut buf: Vec<u8> = Vec::new();
    let (_, results) = evaluate(&ev, 1, Some(&mut buf), &|| {}).unwrap();
    let lines = read_trace(&buf[..], 10_000).unwrap();
    assert_eq!(lines.len(), results[0].paths[0].len());
    assert!(lines.iter().all(|l| l.v == TRACE_VERSION));
    assert_eq!(lines[0].field, Some(make(0).field));
    assert!(lines[1..].iter().all(|l| l.field.is_none()));
    assert!(
        lines[0].plans.is_empty(),
        "nothing planned before the first tick"
    );
    let planned = lines[0].robots.len();
    for w in lines.windows(2) {
        let (before, now) = (&w[0], &w[1]);
        assert_eq!(now.plans.len(), planned, "every robot plans every tick");
        for p in &now.plans {
            // A plan starts where the robot was when it planned (no noise), to 1 mm.
            let r = before
                .robots
                .iter()
                .find(|r| r.id == p.id && r.team == p.team)
                .unwrap();
            assert!((p.traj[0] - r.pos).abs().max_element() <= 0.0005 + 1e-12);
            assert_eq!(p.traj_dt, TRAJ_SAMPLE_DT);
            assert!(p.traj_t >= (p.traj.len() as f64 - 2.0) * p.traj_dt - 1e-9);
            assert!(p.ms >= 0.0);
        }
    }
    let events: usize = lines.iter().map(|l| l.events.len()).sum();
    assert_eq!(events as u32, results[0].events.contacts);
    check_obstacles(&lines);
}

/// Version 3: from the first tick on, our team's obstacles: the field border, one per
/// robot, each opponent a circle where it stood when our team planned.
fn check_obstacles(lines: &[sslplan_sim::trace::TraceLine]) {
    use sslplan_sim::scenario::Side;
    use sslplan_sim::trace::{TraceObstacleKind as K, TraceShape};
    assert!(lines[0].obstacles.is_empty(), "nothing planned yet");
    for w in lines.windows(2) {
        let (before, now) = (&w[0], &w[1]);
        let count = |k: K| now.obstacles.iter().filter(|o| o.kind == k).count();
        let side = |s: Side| before.robots.iter().filter(|r| r.team == s).count();
        assert_eq!(count(K::Border), 1);
        assert_eq!(count(K::Own), side(Side::Own));
        assert_eq!(count(K::Opponent), side(Side::Opponent));
        for r in before.robots.iter().filter(|r| r.team == Side::Opponent) {
            let at_robot = now.obstacles.iter().any(|o| match o.shape {
                TraceShape::Circle([x, y, radius]) => {
                    o.kind == K::Opponent
                        && (x - r.pos.x).abs() <= 0.0006
                        && (y - r.pos.y).abs() <= 0.0006
                        && radius >= 0.18
                }
                _ => false,
            });
            assert!(at_robot, "no obstacle at opponent {}", r.id);
        }
    }
}

#[test]
fn version_2_lines_still_load_without_obstacles() {
    let v2 = r#"{"v":2,"run":0,"t":0,"robots":[],"ball":null,"plans":[],"events":[]}"#;
    let lines = read_trace(v2.as_bytes(), 10).unwrap();
    assert_eq!(lines[0].v, 2);
    assert!(lines[0].obstacles.is_empty());
    let nan = r#"{"v":3,"run":0,"t":0,"robots":[],"ball":null,"obstacles":[{"kind":"ball","shape":{"circle":[0,0,1e999]}}]}"#;
    assert!(read_trace(nan.as_bytes(), 10).is_err());
}

#[test]
fn version_1_lines_still_load() {
    let v1 = concat!(
        r#"{"run":0,"t":0,"robots":[{"id":0,"team":"own","pos":[1.5,-2],"vel":[0,0]}],"ball":{"pos":[0,0]}}"#,
        "\n",
        r#"{"run":0,"t":0.01,"robots":[{"id":0,"team":"opponent","pos":[1.5,-2],"vel":[0.1,0]}],"ball":null}"#,
        "\n"
    );
    let lines = read_trace(v1.as_bytes(), 10).unwrap();
    assert_eq!(lines.len(), 2);
    assert_eq!(lines[0].v, 1);
    assert_eq!(lines[0].robots[0].pos.x, 1.5);
    assert!(lines[1].ball.is_none());
    assert!(lines
        .iter()
        .all(|l| l.plans.is_empty() && l.field.is_none()));
}

#[test]
fn bad_lines_are_errors_naming_the_line() {
    let good = r#"{"run":0,"t":0,"robots":[],"ball":null}"#;
    for (bad, why) in [
        ("not json", ""),
        (
            r#"{"run":0,"t":0,"robots":[],"ball":null,"v":4}"#,
            "version 4",
        ),
        (r#"{"run":0,"t":1e999,"robots":[],"ball":null}"#, ""),
        (r#"{"run":-1,"t":0,"robots":[],"ball":null}"#, ""),
    ] {
        let text = format!("{good}\n\n{bad}\n");
        match read_trace(text.as_bytes(), 10) {
            Err(TraceError::Line { line, why: w }) => {
                assert_eq!(line, 3, "{bad}");
                assert!(w.contains(why), "{w}");
            }
            other => panic!("{bad}: {other:?}"),
        }
    }
    let many = format!("{good}\n").repeat(5);
    assert!(matches!(
        read_trace(many.as_bytes(), 4),
        Err(TraceError::TooLong(4))
    ));
}

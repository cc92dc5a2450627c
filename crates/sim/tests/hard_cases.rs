//! The hard cases of the scenario library (`scenarios/`, README "Hard cases"): each file
//! run on the simulator with the default settings, its outcome checked against what the
//! README documents, by computations from the executed motion (not from the planner).

use glam::DVec2;
use sslplan_sim::sim::REACH_DISTANCE;
use sslplan_sim::{RunResult, ScenarioFile, Sim, SimConfig};
use sslplan_world::{Field, ROBOT_RADIUS};
use std::path::PathBuf;

/// One tick of the run: every robot's position and velocity (m, m/s).
type Tick = Vec<(DVec2, DVec2)>;

/// Runs a library file with the default simulator settings; returns the result and every
/// tick (the start included).
fn run(file: &str) -> (RunResult, Vec<Tick>) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(file);
    let scenario = ScenarioFile::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let mut ticks = Vec::new();
    let result = Sim::new(&scenario, SimConfig::default(), 0).run(|v| {
        ticks.push(v.robots.iter().map(|r| (r.pos, r.vel)).collect());
    });
    (result, ticks)
}

/// Gap between the bodies of robots 0 and 1 (m; negative when they overlap).
fn gap(t: &Tick) -> f64 {
    (t[0].0 - t[1].0).length() - 2.0 * ROBOT_RADIUS
}

#[test]
fn blocked_destination_stops_at_the_obstacle_without_contact() {
    // Robot 0 from (-3, 1) to (1, 1), where an opponent stands.
    let (r, ticks) = run("blocked_destination.json");
    assert_eq!(r.events.contacts, 0);
    assert!(ticks.iter().all(|t| gap(t) >= 0.0));
    let end = ticks.last().unwrap();
    let g = gap(end);
    assert!(
        (0.0..=0.05).contains(&g),
        "ends {g} m from the opponent's edge"
    );
    assert!(end[0].1.length() < 1e-6, "ends at rest: {:?}", end[0].1);
    // It got there: on the side it came from, no further from the point than the gap.
    assert!(end[0].0.x < 1.0 && (end[0].0.y - 1.0).abs() < 1e-6);
    assert!(r.reach_times[0].is_none());
}

#[test]
fn blocked_destination_is_reached_once_the_obstacle_leaves() {
    // The same, but the opponent walks off the destination at 0.5 m/s.
    let (r, ticks) = run("blocked_destination_leaves.json");
    assert_eq!(r.events.contacts, 0);
    assert!(ticks.iter().all(|t| gap(t) >= 0.0));
    assert!(r.reach_times[0].is_some(), "{:?}", r.final_distance);
    assert!((ticks.last().unwrap()[0].0 - DVec2::new(1.0, 1.0)).length() < REACH_DISTANCE);
}

#[test]
fn a_robot_starting_inside_leaves_by_the_quickest_way_and_goes_on() {
    // Robot 0 starts 0.112 m from a standing opponent (the bodies overlap by 0.068 m).
    let (r, ticks) = run("start_inside.json");
    assert_eq!(r.events.contacts, 0, "the start overlap is not a contact");
    assert!(r.reach_times[0].is_some());
    // Never deeper: the gap grows tick after tick while they overlap.
    let inside: Vec<f64> = ticks.iter().map(gap).take_while(|&g| g < 0.0).collect();
    assert!(
        inside.windows(2).all(|w| w[1] >= w[0] - 1e-12),
        "{inside:?}"
    );
    // Quickest way out: from rest at 3 m/s^2 straight away it takes sqrt(2 d / a); the
    // robot needs at most 25 % more (plus a tick for the first plan).
    let depth = -gap(&ticks[0]);
    let physical = (2.0 * depth / 3.0).sqrt();
    let dt = 0.01;
    assert!(
        (r.time_inside[0] - inside.len() as f64 * dt).abs() < dt + 1e-9,
        "time inside {} vs {} ticks",
        r.time_inside[0],
        inside.len()
    );
    assert!(
        r.time_inside[0] <= 1.25 * physical + dt,
        "{} s inside, physically {physical} s",
        r.time_inside[0]
    );
    assert!(gap(ticks.last().unwrap()) > 0.0);
}

#[test]
fn the_border_is_hard_when_an_opponent_blocks_the_way_along_it() {
    // Along the bottom field line past two opponents: the way round lies on the field.
    let (r, ticks) = run("border_squeeze.json");
    assert_eq!(r.events.contacts, 0);
    assert_eq!(r.events.field_exits, 0);
    assert!(r.reach_times[0].is_some());
    // The whole robot stays on the field (the default border margin), to the chord error.
    let allowed = Field::DIVISION_A.playing_area().grown(-ROBOT_RADIUS + 1e-3);
    assert!(ticks.iter().all(|t| allowed.contains(t[0].0)));
}

#[test]
fn path_metrics_match_the_executed_motion() {
    let (r, ticks) = run("blocked_destination.json");
    // The smallest gap over the run, from the ticks.
    let min_gap = ticks.iter().map(gap).fold(f64::INFINITY, f64::min);
    assert!((r.min_clearance[0] - min_gap).abs() < 1e-12);
    // The direct trajectory all the way: no intermediate destination ever.
    assert_eq!(r.intermediate_switches[0], 0);
    // Straight along y = 1 once freed: the summary's path ratio is 1.
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios/blocked_destination_leaves.json");
    let scenario = ScenarioFile::load(&path).unwrap();
    let ev = sslplan_sim::Evaluation {
        name: "leaves".into(),
        scenario: &|_| scenario.clone(),
        runs: 1,
        seed: 0,
        config: SimConfig::default(),
    };
    let (summary, _) = sslplan_sim::evaluate(&ev, 1, None, &|| {}).unwrap();
    let ratio = summary.path_length_ratio.unwrap();
    assert!((ratio.max - 1.0).abs() < 1e-9, "{ratio:?}");
    assert_eq!(summary.intermediate_switches_per_s.unwrap().max, 0.0);
}

/// The smallest gap between robot 0's body and any other robot's over the run (m).
fn min_gap_to_others(ticks: &[Tick]) -> f64 {
    ticks
        .iter()
        .flat_map(|t| {
            t.iter()
                .skip(1)
                .map(move |o| (t[0].0 - o.0).length() - 2.0 * ROBOT_RADIUS)
        })
        .fold(f64::INFINITY, f64::min)
}

/// Length of robot 0's executed path (m), from the ticks.
fn path_length(ticks: &[Tick]) -> f64 {
    ticks
        .windows(2)
        .map(|w| (w[1][0].0 - w[0][0].0).length())
        .sum()
}

/// A trap the global path gets out of: reached, no contact, no field exit, never closer
/// than touching to any robot; returns the ticks.
fn escapes(file: &str) -> Vec<Tick> {
    let (r, ticks) = run(file);
    assert!(r.reach_times[0].is_some(), "{file}: {:?}", r.final_distance);
    assert_eq!(r.events.contacts, 0, "{file}");
    assert_eq!(r.events.field_exits, 0, "{file}");
    assert!(min_gap_to_others(&ticks) >= 0.0, "{file}");
    ticks
}

#[test]
fn the_papers_wall_is_passed_through_the_top_gap_on_a_near_shortest_path() {
    let ticks = escapes("trap_wall.json");
    // The wall's top robot stands at (-3, 3.09); robot 0 must pass above its body.
    let top = DVec2::new(-3.0, -4.41 + 0.25 * 30.0);
    let crossing = ticks
        .windows(2)
        .find(|w| w[0][0].0.x < -3.0 && w[1][0].0.x >= -3.0)
        .map(|w| w[1][0].0.y)
        .expect("crosses x = -3");
    assert!(
        crossing > top.y + 2.0 * ROBOT_RADIUS,
        "crossed at y = {crossing}"
    );
    let allowed = Field::DIVISION_A.playing_area().grown(-ROBOT_RADIUS + 1e-3);
    assert!(ticks.iter().all(|t| allowed.contains(t[0].0)));
    // Shortest on-field path: round the top robot's body, at least the two straight legs
    // via the point two radii above its center.
    let (s, d) = (DVec2::new(-4.5, -2.0), DVec2::new(-1.5, -2.0));
    let p = top + DVec2::new(0.0, 2.0 * ROBOT_RADIUS);
    let shortest = s.distance(p) + p.distance(d);
    let driven = path_length(&ticks);
    assert!(driven <= 1.2 * shortest, "{driven} m vs {shortest} m");
}

#[test]
fn a_wall_with_one_gap_elsewhere_is_passed_through_it() {
    let ticks = escapes("trap_wall_gap.json");
    let crossing = ticks
        .windows(2)
        .find(|w| w[0][0].0.x < 0.0 && w[1][0].0.x >= 0.0)
        .map(|w| w[1][0].0.y)
        .expect("crosses x = 0");
    assert!((crossing + 2.0).abs() < 0.4, "crossed at y = {crossing}");
}

#[test]
fn a_pocket_open_away_from_the_destination_is_left_through_its_mouth() {
    let ticks = escapes("trap_u_pocket.json");
    // The mouth is at x < -0.9: the robot has to go there before heading for x = 3.
    assert!(ticks.iter().any(|t| t[0].0.x < -0.9));
}

#[test]
fn a_narrow_corridor_is_driven_through() {
    let ticks = escapes("trap_corridor.json");
    // Inside the corridor (|x| < 2.5) the robot keeps between the rows.
    assert!(ticks
        .iter()
        .filter(|t| t[0].0.x.abs() < 2.5)
        .all(|t| t[0].0.y.abs() < 0.34 - 2.0 * ROBOT_RADIUS + 1e-9));
}

#[test]
fn a_channel_entered_from_the_side_is_driven_through_at_every_width() {
    for (file, half) in [
        ("trap_channel_050.json", 0.34),
        ("trap_channel_080.json", 0.49),
        ("trap_channel_120.json", 0.69),
    ] {
        let ticks = escapes(file);
        // Through the channel: between the rows at x = 0.
        let y = ticks
            .windows(2)
            .find(|w| w[0][0].0.x < 0.0 && w[1][0].0.x >= 0.0)
            .map(|w| w[1][0].0.y)
            .expect("crosses x = 0");
        assert!(
            y.abs() < half - 2.0 * ROBOT_RADIUS + 1e-9,
            "{file}: y = {y}"
        );
    }
}

#[test]
fn without_any_way_the_robot_holds_at_rest_outside_the_lattice() {
    let (r, ticks) = run("trap_lattice.json");
    assert!(r.reach_times[0].is_none());
    assert_eq!(r.events.contacts, 0);
    assert!(min_gap_to_others(&ticks) >= 0.0);
    let end = ticks.last().unwrap()[0];
    assert!(end.1.length() < 0.01, "ends moving: {:?}", end.1);
    // No oscillation: over the last 4 s (400 ticks) it stays within 2 cm.
    let last = &ticks[ticks.len() - 400..];
    assert!(last.iter().all(|t| (t[0].0 - end.0).length() < 0.02));
    // Nearer to the destination than it started, just outside the lattice (x >= 4.05,
    // y >= 1.95 holds its robots).
    let dest = DVec2::new(5.5, 4.0);
    assert!(end.0.distance(dest) < DVec2::new(-5.75, -4.25).distance(dest) - 5.0);
    assert!(
        end.0.x < 4.05 - 2.0 * ROBOT_RADIUS || end.0.y < 1.95 - 2.0 * ROBOT_RADIUS,
        "ends at {:?}",
        end.0
    );
}

#[test]
fn rows_seed_11_crosses_without_bot_crashes() {
    // The file is `rows` seed 11 (16 against 16, every robot crossing the half-way line),
    // where two robots of one team planned side by side dodged into each other at 2 m/s
    // closing speed; planned in priority order, the later one gives way.
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/rows_seed_11.json");
    let file = ScenarioFile::load(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(file, sslplan_sim::scenario::rows(11, 16));
    let (r, _) = run("rows_seed_11.json");
    assert!(r.reach_times.iter().all(Option::is_some));
    assert_eq!(r.events.bot_crashes, 0);
    assert_eq!(r.events.contacts, 0);
}

#[test]
fn rows_seeds_that_crashed_before_cross_without_bot_crashes() {
    // `rows` seeds with a bot crash before our robots planned in priority order (16, 46,
    // 76, 80), and before braking for the closing speed of moving opponents (12, 56, 57, 74).
    for seed in [12, 16, 46, 56, 57, 74, 76, 80] {
        let s = sslplan_sim::scenario::rows(seed, 16);
        let r = Sim::new(&s, SimConfig::default(), seed).run(|_| {});
        assert!(r.reach_times.iter().all(Option::is_some), "seed {seed}");
        assert_eq!(r.events.bot_crashes, 0, "seed {seed}");
    }
}

#[test]
fn rows_seeds_that_crashed_with_the_priority_map_cross_without_bot_crashes() {
    // `rows` seeds with bot crashes between robots of one team while the priority map
    // neglected lower robots entirely (1, 18 with 2, 26, 88 with 3): now a lower robot
    // within reach is not neglected and the safety verdict steps against every robot.
    let mut config = SimConfig::default();
    config.team.priority_map = true;
    for seed in [1, 18, 26, 88] {
        let s = sslplan_sim::scenario::rows(seed, 16);
        let r = Sim::new(&s, config, seed).run(|_| {});
        assert!(r.reach_times.iter().all(Option::is_some), "seed {seed}");
        assert_eq!(r.events.bot_crashes, 0, "seed {seed}: {:?}", r.events);
    }
}

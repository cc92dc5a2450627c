//! Controller tests: targets, HALT and STOP, and a closed loop against the peer simulator
//! (in process, no network) with the vision filter in between.

use super::*;
use crate::filter::{FilterParams, VisionFilter};
use crate::peer_sim::{PeerSim, PeerSimConfig};
use crate::wire::decode_vision;
use prost::Message;
use sslplan_world::{Division, ROBOT_RADIUS};

#[test]
fn rows_slots_are_distinct_inside_and_across_the_center_line() {
    for (div, n) in [(Division::DivisionA, 11u32), (Division::DivisionB, 6)] {
        let field = Field::of(div);
        let ids: Vec<RobotId> = (0..n).collect();
        for team in [Team::Blue, Team::Yellow] {
            // Kick-off formation: blue on negative x, yellow on positive x.
            let start = |t: Team| Some(DVec2::new(if t == Team::Blue { -2.0 } else { 2.0 }, 0.3));
            let t = rows_targets(
                rows_x(team, start(team), start(team.opponent())),
                &field,
                &ids,
            );
            assert_eq!(t.len(), n as usize);
            let slots: Vec<DVec2> = t.values().map(|t| t.pos()).collect();
            for (i, a) in slots.iter().enumerate() {
                assert!(field.playing_area().grown(-0.3).contains(*a));
                // Blue starts on negative x and ends on positive x; yellow the other way.
                assert_eq!(a.x > 0.0, team == Team::Blue);
                for b in &slots[i + 1..] {
                    assert!((*a - *b).length() >= 0.5);
                }
            }
        }
    }
}

#[test]
fn targets_file_parsing() {
    let t =
        parse_targets(r#"{"0": {"x": 1.0, "y": -2.0, "orientation": 0.5}, "3": {"x": 0, "y": 0}}"#)
            .unwrap();
    assert_eq!(
        t[&0],
        Target {
            x: 1.0,
            y: -2.0,
            orientation: 0.5
        }
    );
    assert_eq!(t[&3].orientation, 0.0);
    assert!(parse_targets(r#"{"a": {"x": 1, "y": 2}}"#).is_err());
    assert!(parse_targets(r#"{"16": {"x": 1, "y": 2}}"#).is_err());
    assert!(parse_targets(r#"{"1": {"x": 1}}"#).is_err());
    assert!(parse_targets("[1, 2").is_err());
}

fn world_with(robots: &[(RobotId, DVec2, DVec2)], ball: Option<DVec2>) -> WorldState {
    WorldState {
        time: 1.0,
        robots: robots
            .iter()
            .map(|&(id, pos, vel)| crate::filter::TrackedRobot {
                team: Team::Blue,
                id,
                pos,
                vel,
                orientation: 0.0,
                angular_vel: 0.0,
                last_seen: 1.0,
            })
            .collect(),
        ball: ball.map(|pos| crate::filter::TrackedBall {
            pos,
            vel: DVec2::ZERO,
            last_seen: 1.0,
        }),
    }
}

fn speed(c: &RobotCmd) -> f64 {
    let (f, l, _) = c.motion.unwrap().to_local(0.0).unwrap();
    DVec2::new(f, l).length()
}

#[test]
fn halt_and_vision_timeout_stop_every_robot() {
    let targets =
        parse_targets(r#"{"0": {"x": 3, "y": 0}, "1": {"x": 3, "y": 1}, "2": {"x": 0, "y": 3}}"#)
            .unwrap();
    let mut c = Controller::new(
        Team::Blue,
        Field::DIVISION_A,
        ControlParams::default(),
        targets,
    );
    // Robots 0 and 1 driving fast; robot 2 not seen.
    let world = world_with(
        &[
            (0, DVec2::new(-2.0, 0.0), DVec2::new(2.0, 0.0)),
            (1, DVec2::new(-2.0, 1.0), DVec2::new(2.0, 0.0)),
        ],
        None,
    );
    let mut out = Vec::new();
    c.cycle(&world, 1.0, RefCommand::Play(2), Override::None, &mut out);
    assert_eq!(out.len(), 2);
    assert!(out.iter().all(|c| speed(c) > 1.5));
    for why in [Override::Halt, Override::VisionTimeout] {
        c.cycle(&world, 1.01, RefCommand::Halt, why, &mut out);
        assert_eq!(out.len(), 3, "every driven robot, seen or not");
        for cmd in &out {
            assert_eq!(cmd.motion, Some(Motion::STOP));
        }
    }
}

#[test]
fn stop_limits_speed_and_keeps_away_from_the_ball() {
    // Robot 0 is told to go right onto the ball.
    let targets = parse_targets(r#"{"0": {"x": 0.0, "y": 0.0}}"#).unwrap();
    let mut c = Controller::new(
        Team::Blue,
        Field::DIVISION_A,
        ControlParams::default(),
        targets,
    );
    let mut sim = PeerSim::new(PeerSimConfig {
        robots_per_team: 1,
        realism: sslplan_sim::realism::Realism {
            cameras: 4,
            camera_overlap_m: 0.2,
            ..sslplan_sim::realism::Realism::IDEAL
        },
        ..PeerSimConfig::new(Division::DivisionA)
    });
    let mut filter = VisionFilter::new(FilterParams::default());
    let mut world = WorldState::default();
    let mut out = Vec::new();
    let mut max_speed: f64 = 0.0;
    for _ in 0..500 {
        for p in sim.detection_packets() {
            let d = decode_vision(&p.encode_to_vec())
                .unwrap()
                .detection
                .unwrap();
            filter.add_frame(&d);
        }
        filter.world_at(sim.time, &mut world);
        c.cycle(&world, sim.time, RefCommand::Stop, Override::None, &mut out);
        for cmd in &out {
            max_speed = max_speed.max(speed(cmd));
        }
        sim.apply_commands(Team::Blue, &out);
        for _ in 0..5 {
            sim.step(0.002);
        }
        let r = sim.robots.iter().find(|r| r.team == Team::Blue).unwrap();
        max_speed = max_speed.max(r.vel.length());
        assert!(
            (r.pos - sim.ball_pos).length() > 0.5 + ROBOT_RADIUS - 0.02,
            "{:?}",
            r.pos
        );
    }
    assert!(max_speed <= 1.5, "max speed {max_speed}");
    let r = sim.robots.iter().find(|r| r.team == Team::Blue).unwrap();
    // It ends next to the restricted circle, between the circle and where it came from.
    let d = (r.pos - sim.ball_pos).length();
    assert!(d < 0.5 + ROBOT_RADIUS + 0.15, "ended {d} m from the ball");
}

/// Runs both teams against the in-process peer simulator for `seconds`; returns the sim.
/// Test-only overrides for the parameter study [`tune_crossing`] (unset in CI).
fn envf(k: &str) -> Option<f64> {
    std::env::var(k).ok().and_then(|d| d.parse().ok())
}

fn test_params() -> ControlParams {
    let mut p = ControlParams::default();
    if let Some(v) = envf("LA") {
        p.lookahead = v;
    }
    if let Some(v) = envf("OH") {
        p.team.opponent.horizon = v;
        p.team.opponent.moving_horizon = v;
    }
    if let Some(v) = envf("OA") {
        p.team.opponent.acc = v;
    }
    if let Some(v) = envf("OM") {
        p.team.opponent.radius = 2.0 * sslplan_world::ROBOT_RADIUS + v;
    }
    if let Some(v) = envf("VMAX") {
        p.team.limits.vmax = v;
    }
    p
}

fn centroid(sim: &PeerSim, team: Team) -> Option<DVec2> {
    let p: Vec<DVec2> = sim
        .robots
        .iter()
        .filter(|r| r.team == team)
        .map(|r| r.pos)
        .collect();
    (!p.is_empty()).then(|| p.iter().sum::<DVec2>() / p.len() as f64)
}

/// `delay`: commands reach the simulator this many 10 ms frames late (0: at once), as over
/// the network.
fn closed_loop(
    div: Division,
    teams: &[Team],
    seconds: f64,
    delay: usize,
) -> (PeerSim, Vec<Controller>, WorldState) {
    let (sim, ctl, world, _) = closed_loop_from(div, teams, seconds, delay, |_| {});
    (sim, ctl, world)
}

/// [`closed_loop`] from the start positions `place` sets; also returns the smallest
/// blue-yellow distance (m, true state) during the run.
fn closed_loop_from(
    div: Division,
    teams: &[Team],
    seconds: f64,
    delay: usize,
    place: impl Fn(&mut PeerSim),
) -> (PeerSim, Vec<Controller>, WorldState, f64) {
    let mut queue: std::collections::VecDeque<(Team, Vec<RobotCmd>)> = Default::default();
    let mut cfg = PeerSimConfig::new(div);
    cfg.seed = envf("SEED").map(|s| s as u64).unwrap_or(1);
    let mut sim = PeerSim::new(cfg);
    place(&mut sim);
    let field = *sim.field();
    let ids: Vec<RobotId> = (0..cfg.robots_per_team).collect();
    let mut ctl: Vec<Controller> = teams
        .iter()
        .map(|&t| {
            let x = rows_x(t, centroid(&sim, t), centroid(&sim, t.opponent()));
            Controller::new(t, field, test_params(), rows_targets(x, &field, &ids))
        })
        .collect();
    let mut min_distance = f64::INFINITY;
    let mut filter = VisionFilter::new(FilterParams::default());
    let mut world = WorldState::default();
    let mut out = Vec::new();
    let steps = (seconds * 100.0) as usize;
    for _ in 0..steps {
        for p in sim.detection_packets() {
            let d = decode_vision(&p.encode_to_vec())
                .unwrap()
                .detection
                .unwrap();
            filter.add_frame(&d);
        }
        let comp = envf("COMP").unwrap_or(0.0);
        filter.world_at(sim.time + comp, &mut world);
        for c in &mut ctl {
            c.cycle(
                &world,
                sim.time + comp,
                RefCommand::Play(3),
                Override::None,
                &mut out,
            );
            queue.push_back((c.team(), out.clone()));
        }
        while queue.len() > delay * teams.len() {
            let (team, cmds) = queue.pop_front().unwrap();
            sim.apply_commands(team, &cmds);
        }
        for _ in 0..5 {
            sim.step(0.002);
        }
        for b in sim.robots.iter().filter(|r| r.team == Team::Blue) {
            for y in sim.robots.iter().filter(|r| r.team == Team::Yellow) {
                min_distance = min_distance.min((b.pos - y.pos).length());
            }
        }
    }
    filter.world_at(sim.time, &mut world);
    (sim, ctl, world, min_distance)
}

#[test]
fn rows_cross_from_one_touch_line_as_the_er_force_simulator_starts() {
    // Both teams on one touch line: blue at x = +2.8 ... +5.8, yellow at -2.8 ... -5.8.
    let (sim, ctl, world, min_distance) = closed_loop_from(
        Division::DivisionA,
        &[Team::Blue, Team::Yellow],
        12.0,
        1,
        |sim| {
            let y = -sim.field().width / 2.0 + 0.3;
            for r in &mut sim.robots {
                let x = 2.8 + 0.3 * f64::from(r.id);
                r.pos = DVec2::new(if r.team == Team::Blue { x } else { -x }, y);
            }
        },
    );
    eprintln!(
        "rows from one touch line: min blue-yellow distance {min_distance:.3} m, crashes {}",
        sim.contact_stats().crashes
    );
    for c in &ctl {
        for (&id, t) in c.targets() {
            // Blue started on +x, so its rows are on -x; yellow the other way.
            assert_eq!(t.x < 0.0, c.team() == Team::Blue);
            let r = sim.robots.iter().find(|r| r.team == c.team() && r.id == id);
            assert!((r.unwrap().pos - t.pos()).length() < 0.05, "{r:?} vs {t:?}");
            assert!(c.arrived(&world, id));
        }
    }
    assert!(
        min_distance < 0.5,
        "the teams never came close: {min_distance}"
    );
    // Not asserted: the mirror-symmetric head-on crossing ends in bot crashes between robots
    // of equal id (the planner's avoidance, not the choice of rows); printed above.
}

#[test]
fn rows_side_is_across_from_the_centroid() {
    let at = |x: f64| Some(DVec2::new(x, -1.0));
    // Opposite halves: each team to the other one, 1 m from the center line.
    assert_eq!(rows_x(Team::Blue, at(4.3), at(-4.3)), -1.0);
    assert_eq!(rows_x(Team::Yellow, at(-4.3), at(4.3)), 1.0);
    assert_eq!(rows_x(Team::Blue, at(-2.0), at(2.0)), 1.0);
    // The same half: both across, yellow's row further out.
    assert_eq!(rows_x(Team::Blue, at(3.0), at(2.0)), -1.0);
    assert_eq!(rows_x(Team::Yellow, at(2.0), at(3.0)), -1.6);
    // Nothing seen or on the center line: blue to +x, yellow to -x.
    assert_eq!(rows_x(Team::Blue, None, None), 1.0);
    assert_eq!(rows_x(Team::Yellow, at(0.05), None), -1.0);
    assert_eq!(rows_x(Team::Blue, at(f64::NAN), None), 1.0);
}

#[test]
fn closed_loop_rows_division_b_both_teams_cross_without_crash() {
    let (sim, ctl, world) = closed_loop(Division::DivisionB, &[Team::Blue, Team::Yellow], 8.0, 0);
    for c in &ctl {
        for (&id, t) in c.targets() {
            // Judged on the simulator's true state, and on the filtered world.
            let r = sim
                .robots
                .iter()
                .find(|r| r.team == c.team() && r.id == id)
                .unwrap();
            assert!(
                (r.pos - t.pos()).length() < 0.05 && r.vel.length() < 0.1,
                "{r:?} vs {t:?}"
            );
            assert!(
                c.arrived(&world, id),
                "{:?} {id}: {:?}",
                c.team(),
                world.robot(c.team(), id)
            );
        }
    }
    assert_eq!(sim.contact_stats().crashes, 0, "{:?}", sim.contact_log);
}

#[test]
fn closed_loop_rows_division_b_blue_through_standing_yellow_without_crash() {
    let (sim, ctl, _world) = closed_loop(Division::DivisionB, &[Team::Blue], 8.0, 0);
    for (&id, t) in ctl[0].targets() {
        let r = sim
            .robots
            .iter()
            .find(|r| r.team == Team::Blue && r.id == id)
            .unwrap();
        assert!(
            (r.pos - t.pos()).length() < 0.05 && r.vel.length() < 0.1,
            "{r:?} vs {t:?}"
        );
    }
    assert_eq!(sim.contact_stats().crashes, 0, "{:?}", sim.contact_log);
}

#[test]
fn closed_loop_rows_division_a_both_teams_cross_without_crash() {
    let (sim, ctl, world) = closed_loop(Division::DivisionA, &[Team::Blue, Team::Yellow], 10.0, 1);
    for c in &ctl {
        for (&id, t) in c.targets() {
            let r = sim
                .robots
                .iter()
                .find(|r| r.team == c.team() && r.id == id)
                .unwrap();
            assert!(
                (r.pos - t.pos()).length() < 0.05 && r.vel.length() < 0.1,
                "{r:?} vs {t:?}"
            );
            assert!(c.arrived(&world, id));
        }
    }
    assert_eq!(sim.contact_stats().crashes, 0, "{:?}", sim.contact_log);
}

#[test]
#[ignore = "parameter study, prints crash counts"]
fn tune_crossing() {
    let mut crashes = 0;
    let mut contacts = 0;
    let mut unreached = 0;
    for delay in [1, 2] {
        for seed in 1..=3 {
            std::env::set_var("SEED", seed.to_string());
            let (sim, ctl, _) = closed_loop(
                Division::DivisionA,
                &[Team::Blue, Team::Yellow],
                10.0,
                delay,
            );
            crashes += sim.contact_stats().crashes;
            contacts += sim.contact_stats().contacts;
            for c in &ctl {
                for (&id, t) in c.targets() {
                    let r = sim
                        .robots
                        .iter()
                        .find(|r| r.team == c.team() && r.id == id)
                        .unwrap();
                    if (r.pos - t.pos()).length() > 0.05 {
                        unreached += 1;
                    }
                }
            }
        }
    }
    eprintln!("TUNE crashes {crashes} contacts {contacts} unreached {unreached}");
}

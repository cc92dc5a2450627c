//! The game states in closed loop: the peer simulator, the vision filter and blue's
//! controller, driven by referee packets built here (encoded and decoded as on the wire),
//! with the simulator's clock. Blue's targets lie inside the state's forbidden zone, and
//! blue is driven into it in play first. Judged on the simulator's true state against zones
//! written out here from the rules' distances: 1.0 s after the state begins no robot is
//! inside one and none enters one afterwards; under ball placement no robot drives faster
//! than 1.5 m/s from then on, in a break none faster than 0.05 m/s. The targets lie at most
//! about 0.5 m deep in a zone: leaving a zone `d` deep from rest takes at least
//! `2 sqrt(d / a)` at acceleration `a` (1.15 s for 1 m at 3 m/s^2), so deeper starts cannot
//! comply within 1.0 s.

use super::*;
use crate::filter::{FilterParams, VisionFilter};
use crate::peer_sim::{PeerSim, PeerSimConfig};
use crate::proto;
use crate::wire::{decode_referee, decode_vision};
use prost::Message;
use sslplan_world::{Division, ROBOT_RADIUS};

const R: f64 = ROBOT_RADIUS;

/// A referee packet of `command` with the designated position `place` (m), blue on the
/// negative half and blue's goalkeeper 0, decoded as the runner does.
fn referee(command: proto::referee::Command, place: Option<DVec2>, counter: u32) -> RefereeState {
    let mut r = proto::Referee {
        packet_timestamp: 1,
        stage: 1,
        command: command as i32,
        command_counter: counter,
        command_timestamp: 1,
        blue_team_on_positive_half: Some(false),
        designated_position: place.map(|p| proto::referee::Point {
            x: (p.x * 1000.0) as f32,
            y: (p.y * 1000.0) as f32,
        }),
        ..Default::default()
    };
    r.blue.goalkeeper = 0;
    r.yellow.goalkeeper = 0;
    decode_referee(&r.encode_to_vec()).unwrap()
}

/// Distance from `p` to the segment `a`-`b` by dense sampling.
fn dist_to_segment(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    (0..=2000)
        .map(|i| (p - a.lerp(b, f64::from(i) / 2000.0)).length())
        .fold(f64::INFINITY, f64::min)
}

struct Case {
    name: &'static str,
    ball: DVec2,
    /// The commands in order (each held until the next), the first at the state's start.
    command: proto::referee::Command,
    place: Option<DVec2>,
    /// Blue's targets, inside the zone.
    targets: Vec<(RobotId, DVec2)>,
    /// Depth of robot `id` at `p` into the zone (m, > 0 inside).
    depth: fn(RobotId, DVec2) -> f64,
    /// Speed limit after 1.0 s (m/s).
    speed_limit: f64,
}

#[derive(Debug)]
struct Measured {
    worst_depth_after: f64,
    comply_time: f64,
    worst_speed_after: f64,
    worst_depth_at_start: f64,
}

fn run(case: &Case) -> Measured {
    let mut cfg = PeerSimConfig::new(Division::DivisionB);
    cfg.seed = 3;
    let mut sim = PeerSim::new(cfg);
    let field = *sim.field();
    sim.set_ball(case.ball, DVec2::ZERO);
    let targets: BTreeMap<RobotId, Target> = case
        .targets
        .iter()
        .map(|&(id, p)| {
            let t = Target {
                x: p.x,
                y: p.y,
                orientation: 0.0,
            };
            (id, t)
        })
        .collect();
    let mut ctl = Controller::new(Team::Blue, field, ControlParams::default(), targets);
    let mut filter = VisionFilter::new(FilterParams::default());
    let mut world = WorldState::default();
    let mut out = Vec::new();
    let play = referee(proto::referee::Command::ForceStart, None, 1);
    let state = referee(case.command, case.place, 2);
    // 3 s of play towards the targets, then the state for 4 s.
    let (t_play, t_state) = (3.0, 4.0);
    let mut m = Measured {
        worst_depth_after: f64::NEG_INFINITY,
        comply_time: 0.0,
        worst_speed_after: 0.0,
        worst_depth_at_start: f64::NEG_INFINITY,
    };
    let steps = ((t_play + t_state) * 100.0) as usize;
    for k in 0..steps {
        let t = k as f64 * 0.01;
        let r = if t < t_play { &play } else { &state };
        ctl.set_referee(r);
        for p in sim.detection_packets() {
            let d = decode_vision(&p.encode_to_vec())
                .unwrap()
                .detection
                .unwrap();
            filter.add_frame(&d);
        }
        filter.world_at(sim.time, &mut world);
        ctl.cycle(&world, sim.time, r.command, Override::None, &mut out);
        sim.apply_commands(Team::Blue, &out);
        for _ in 0..5 {
            sim.step(0.002);
        }
        if t < t_play {
            continue;
        }
        let since = t + 0.01 - t_play;
        for rb in sim.robots.iter().filter(|r| r.team == Team::Blue) {
            let d = (case.depth)(rb.id, rb.pos);
            if since <= 0.0101 {
                m.worst_depth_at_start = m.worst_depth_at_start.max(d);
            }
            if d > 0.0 {
                m.comply_time = since;
            }
            if since >= 1.0 {
                m.worst_depth_after = m.worst_depth_after.max(d);
                m.worst_speed_after = m.worst_speed_after.max(rb.vel.length());
            }
        }
    }
    eprintln!(
        "RULES-LOOP {:<24} depth at start {:+.3} m, worst depth after 1 s {:+.3} m, \
         compliant {:.2} s after the state began, top speed after 1 s {:.2} m/s",
        case.name, m.worst_depth_at_start, m.worst_depth_after, m.comply_time, m.worst_speed_after
    );
    m
}

fn check(case: &Case) {
    let m = run(case);
    if case.speed_limit > 0.1 {
        assert!(
            m.worst_depth_at_start > 0.0,
            "{}: nobody started inside: {m:?}",
            case.name
        );
    }
    assert!(m.worst_depth_after <= 0.0, "{}: {m:?}", case.name);
    assert!(m.comply_time <= 1.0, "{}: {m:?}", case.name);
    assert!(
        m.worst_speed_after <= case.speed_limit,
        "{}: {m:?}",
        case.name
    );
}

/// Six targets in a ring of `radius` around `c`.
fn ring(c: DVec2, radius: f64) -> Vec<(RobotId, DVec2)> {
    (0..6)
        .map(|i| {
            let a = f64::from(i) * std::f64::consts::TAU / 6.0 + 0.3;
            (i, c + DVec2::from_angle(a) * radius)
        })
        .collect()
}

#[test]
fn closed_loop_opponent_ball_placement() {
    check(&Case {
        name: "ball placement (theirs)",
        ball: DVec2::new(0.5, 0.5),
        command: proto::referee::Command::BallPlacementYellow,
        place: Some(DVec2::new(-1.5, -0.5)),
        targets: ring(DVec2::new(-0.5, 0.0), 0.3),
        depth: |_, p| 0.5 + R - dist_to_segment(p, DVec2::new(0.5, 0.5), DVec2::new(-1.5, -0.5)),
        speed_limit: 1.5,
    });
}

#[test]
fn closed_loop_opponent_kickoff() {
    check(&Case {
        name: "kick-off (theirs)",
        ball: DVec2::ZERO,
        command: proto::referee::Command::PrepareKickoffYellow,
        place: None,
        targets: ring(DVec2::new(0.1, 0.0), 0.25),
        depth: |_, p| (p.x + R).max(0.5 + R - p.length()),
        speed_limit: 3.0,
    });
}

#[test]
fn closed_loop_opponent_free_kick() {
    check(&Case {
        name: "free kick (theirs)",
        ball: DVec2::new(-1.0, 1.0),
        command: proto::referee::Command::DirectFreeYellow,
        place: None,
        targets: ring(DVec2::new(-1.0, 1.0), 0.35),
        depth: |_, p| 0.5 + R - (p - DVec2::new(-1.0, 1.0)).length(),
        speed_limit: 3.0,
    });
}

#[test]
fn closed_loop_opponent_penalty() {
    // Yellow kicks at blue's goal (negative x): blue stays at x >= ball.x + 1 m = -1.0 with
    // its whole body; blue's goalkeeper 0 on its goal line (x = -4.5) with its body.
    check(&Case {
        name: "penalty kick (theirs)",
        ball: DVec2::new(-2.0, 0.0),
        command: proto::referee::Command::PreparePenaltyYellow,
        place: None,
        targets: vec![
            (0, DVec2::new(-4.0, 0.2)),
            (1, DVec2::new(-1.4, 0.5)),
            (2, DVec2::new(-1.4, -0.5)),
            (3, DVec2::new(-1.2, 1.0)),
            (4, DVec2::new(-1.2, -1.0)),
            (5, DVec2::new(-1.0, 0.0)),
        ],
        depth: |id, p| {
            if id == 0 {
                // Touching the goal line: the 0.01 m wide line lies inside the field.
                p.x - R + 4.49
            } else {
                (-1.0 + R) - p.x
            }
        },
        speed_limit: 3.0,
    });
}

#[test]
fn closed_loop_timeout_stops_every_robot() {
    // Targets across the field, so that the robots drive fast when the timeout begins.
    check(&Case {
        name: "timeout",
        ball: DVec2::new(0.0, 2.0),
        command: proto::referee::Command::TimeoutBlue,
        place: None,
        targets: (0..6)
            .map(|i| (i, DVec2::new(3.0, f64::from(i) - 2.5)))
            .collect(),
        depth: |_, _| -1.0,
        speed_limit: 0.05,
    });
}

#[test]
fn referee_commands_map_to_game_states_and_restarts_end_when_the_ball_moves() {
    use proto::referee::Command as C;
    let mut g = RefereeContext::default();
    let ball = Some(DVec2::new(0.0, 0.0));
    // No referee message yet: only HALT and STOP constrain, as before.
    assert_eq!(g.game_state(RefCommand::Play(4), ball), GameState::Play);
    assert_eq!(g.game_state(RefCommand::Stop, ball), GameState::Stop);
    let mut feed = |c: C, place: Option<DVec2>, ball: Option<DVec2>| {
        let s = referee(c, place, 1);
        g.update(&s);
        g.game_state(s.command, ball)
    };
    let kick = GameState::Kickoff { by: Team::Yellow };
    assert_eq!(feed(C::PrepareKickoffYellow, None, ball), kick);
    assert_eq!(feed(C::NormalStart, None, ball), kick);
    // 0.04 m: still the kick-off; 0.06 m: play, and it stays play.
    assert_eq!(
        feed(C::NormalStart, None, Some(DVec2::new(0.04, 0.0))),
        kick
    );
    assert_eq!(
        feed(C::NormalStart, None, Some(DVec2::new(0.06, 0.0))),
        GameState::Play
    );
    assert_eq!(feed(C::NormalStart, None, ball), GameState::Play);
    let free = GameState::FreeKick { by: Team::Blue };
    assert_eq!(feed(C::IndirectFreeBlue, None, ball), free);
    assert_eq!(
        feed(C::IndirectFreeBlue, None, Some(DVec2::new(0.0, 0.1))),
        GameState::Play
    );
    assert_eq!(
        feed(C::DirectFreeYellow, None, ball),
        GameState::FreeKick { by: Team::Yellow }
    );
    let pen = GameState::Penalty { by: Team::Blue };
    assert_eq!(feed(C::PreparePenaltyBlue, None, ball), pen);
    assert_eq!(feed(C::NormalStart, None, ball), pen);
    let target = DVec2::new(1.0, -2.0);
    match feed(C::BallPlacementYellow, Some(target), ball) {
        GameState::BallPlacement { by, target: t } => {
            assert_eq!(by, Team::Yellow);
            assert!((t - target).length() < 1e-3);
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(feed(C::BallPlacementBlue, None, ball), GameState::Stop);
    assert_eq!(feed(C::TimeoutYellow, None, ball), GameState::Stopped);
    assert_eq!(feed(C::Halt, None, ball), GameState::Halt);
    assert_eq!(g.goalkeeper(Team::Blue), Some(0));
    assert!(!g.blue_on_positive_half());
    // Half time: a break, whatever the command but HALT.
    let mut s = referee(C::ForceStart, None, 9);
    s.stage = 2;
    g.update(&s);
    assert_eq!(g.game_state(s.command, ball), GameState::Stopped);
    assert_eq!(g.game_state(RefCommand::Halt, ball), GameState::Halt);
}

//! The motion constraints of the game states, checked on a kinematic loop: every robot of
//! blue starts inside the state's forbidden zone (some at speed) and is sent into it; each
//! tick the team planner plans and every robot follows its plan for one tick (its safety
//! verdict applied: an emergency brake brakes at the limit, a slow-down caps the speed).
//! The zones are written out here from the rules' distances (no margin), independent of
//! the planner's obstacles: 1.0 s after the state begins no robot is inside one, none
//! enters one afterwards, and the speed limits hold.

use sslplan_planner::team::{MoveRequest, Role, TeamModel, TeamPlanError, TeamPlanner};
use sslplan_planner::Safety;
use sslplan_world::{
    BallSnapshot, DVec2, Field, GameState, RobotId, RobotSnapshot, Team, WorldSnapshot,
    ROBOT_RADIUS,
};

const DT: f64 = 0.01;
const R: f64 = ROBOT_RADIUS;

/// Distance from `p` to the segment `a`-`b`, by dense sampling (independent of the
/// planner's closed form).
fn dist_to_segment(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    (0..=4000)
        .map(|i| (p - a.lerp(b, i as f64 / 4000.0)).length())
        .fold(f64::INFINITY, f64::min)
}

/// A forbidden zone of one scenario: how deep robot `id` at `p` is inside it (m, > 0
/// inside).
type Depth = dyn Fn(RobotId, DVec2) -> f64;

struct Scenario {
    name: &'static str,
    world: WorldSnapshot,
    requests: Vec<MoveRequest>,
    depth: Box<Depth>,
    /// Speed limit of robot `id` (m/s), from the rules.
    speed_limit: Box<dyn Fn(RobotId) -> f64>,
}

/// What the loop measured.
#[derive(Debug, Default)]
struct Outcome {
    /// Worst depth into a zone from 1.0 s on (m, <= 0 when obeyed).
    worst_after: f64,
    /// The last time any robot was inside a zone (s; 0 when none ever was).
    comply_time: f64,
    /// Worst excess over the speed limit from 1.0 s on (m/s).
    worst_speed_excess: f64,
    /// Final positions.
    final_pos: Vec<(RobotId, DVec2)>,
}

fn blue_robots(world: &mut WorldSnapshot, at: &[(RobotId, DVec2, DVec2)]) {
    for &(id, p, v) in at {
        world
            .robots
            .push(RobotSnapshot::at_rest(Team::Blue, id, p).with_vel(v));
    }
    // Two yellow robots standing far from everything.
    world.robots.push(RobotSnapshot::at_rest(
        Team::Yellow,
        0,
        DVec2::new(0.0, -4.0),
    ));
    world.robots.push(RobotSnapshot::at_rest(
        Team::Yellow,
        1,
        DVec2::new(0.0, 4.0),
    ));
}

fn run(sc: &Scenario, seconds: f64) -> Outcome {
    let model = TeamModel::default();
    let amax = model.limits.amax;
    let mut planner = TeamPlanner::new(Team::Blue, model).unwrap();
    planner.set_parallel(false);
    let mut w = sc.world.clone();
    let mut out = Outcome {
        worst_after: f64::NEG_INFINITY,
        ..Outcome::default()
    };
    let steps = (seconds / DT).round() as usize;
    for k in 0..=steps {
        let t = k as f64 * DT;
        w.time = sc.world.time + t;
        for r in w.robots.iter().filter(|r| r.team == Team::Blue) {
            let d = (sc.depth)(r.id, r.pos);
            if d > 0.0 {
                out.comply_time = t;
            }
            if t >= 1.0 - 1e-9 {
                out.worst_after = out.worst_after.max(d);
                let excess = r.vel.length() - (sc.speed_limit)(r.id);
                out.worst_speed_excess = out.worst_speed_excess.max(excess);
            }
        }
        let plans = planner.plan(&w, &sc.requests).to_vec();
        for plan in plans {
            let r = w
                .robots
                .iter_mut()
                .find(|r| r.team == Team::Blue && r.id == plan.id)
                .unwrap();
            let brake = |v: DVec2| v.clamp_length_max((v.length() - amax * DT).max(0.0));
            let (pos, vel) = match &plan.result {
                Ok(p) => {
                    let (pos, vel) = (p.trajectory.position(DT), p.trajectory.velocity(DT));
                    match p.safety {
                        Safety::EmergencyBrake { .. } => {
                            let v = brake(r.vel);
                            (r.pos + v * DT, v)
                        }
                        Safety::ReduceSpeed { vmax, .. } if vel.length() > vmax => {
                            let v = vel.clamp_length_max(vmax.max(r.vel.length() - amax * DT));
                            (r.pos + v * DT, v)
                        }
                        _ => (pos, vel),
                    }
                }
                Err(_) => {
                    let v = brake(r.vel);
                    (r.pos + v * DT, v)
                }
            };
            r.pos = pos;
            r.vel = vel;
        }
    }
    out.final_pos = w
        .robots
        .iter()
        .filter(|r| r.team == Team::Blue)
        .map(|r| (r.id, r.pos))
        .collect();
    out
}

fn ball_at(w: &mut WorldSnapshot, p: DVec2) {
    w.ball = Some(BallSnapshot {
        pos: p,
        vel: DVec2::ZERO,
    });
}

fn report(sc: &Scenario, o: &Outcome) {
    eprintln!(
        "RULES {:<28} worst depth after 1 s {:+.3} m, compliant from {:.2} s, speed excess {:+.3} m/s",
        sc.name, o.worst_after, o.comply_time, o.worst_speed_excess
    );
    assert!(o.worst_after <= 0.0, "{}: {o:?}", sc.name);
    assert!(o.comply_time <= 1.0, "{}: {o:?}", sc.name);
    assert!(o.worst_speed_excess <= 1e-9, "{}: {o:?}", sc.name);
}

fn placement(by: Team) -> Scenario {
    let mut w = WorldSnapshot::new(0.0, Field::DIVISION_A);
    let (ball, target) = (DVec2::new(-1.0, 1.0), DVec2::new(2.0, 0.0));
    ball_at(&mut w, ball);
    w.game = GameState::BallPlacement { by, target };
    blue_robots(
        &mut w,
        &[
            (0, DVec2::new(0.5, 0.9), DVec2::new(1.0, 0.0)),
            (1, DVec2::new(-1.2, 1.1), DVec2::ZERO),
            (2, DVec2::new(2.1, 0.1), DVec2::new(0.0, -2.0)),
            (3, DVec2::new(-2.0, -2.0), DVec2::ZERO),
        ],
    );
    let placer = if by == Team::Blue { Some(3) } else { None };
    let requests = vec![
        MoveRequest::new(0, DVec2::new(0.5, 0.6)),
        MoveRequest::new(1, ball),
        MoveRequest::new(2, target),
        if placer.is_some() {
            MoveRequest::new(3, ball + DVec2::new(-0.11, 0.0)).with_role(Role::Placer)
        } else {
            MoveRequest::new(3, DVec2::new(0.0, 0.67))
        },
    ];
    let keep = 0.5 + R;
    Scenario {
        name: if by == Team::Blue {
            "ball placement (ours)"
        } else {
            "ball placement (theirs)"
        },
        world: w,
        requests,
        depth: Box::new(move |id, p| {
            if Some(id) == placer {
                f64::NEG_INFINITY
            } else {
                keep - dist_to_segment(p, ball, target)
            }
        }),
        speed_limit: Box::new(move |id| if Some(id) == placer { 3.0 } else { 1.5 }),
    }
}

#[test]
fn ball_placement_keeps_every_robot_but_the_placer_off_ball_target_and_segment() {
    for by in [Team::Yellow, Team::Blue] {
        let sc = placement(by);
        let o = run(&sc, 3.0);
        report(&sc, &o);
        if by == Team::Blue {
            // The placer reaches its place at the ball.
            let p3 = o.final_pos.iter().find(|(id, _)| *id == 3).unwrap().1;
            assert!((p3 - DVec2::new(-1.11, 1.0)).length() < 0.02, "{p3}");
        }
    }
}

#[test]
fn destinations_in_a_zone_move_to_the_nearest_allowed_point() {
    let sc = placement(Team::Yellow);
    let mut planner = TeamPlanner::new(Team::Blue, TeamModel::default()).unwrap();
    let plans = planner.plan(&sc.world, &sc.requests);
    let m = TeamModel::default();
    let keep = 0.5 + R + m.rule_margin + m.rule_destination_clearance;
    let (ball, target) = (DVec2::new(-1.0, 1.0), DVec2::new(2.0, 0.0));
    for (plan, req) in plans.iter().zip(&sc.requests) {
        let dest = plan.result.as_ref().unwrap().dest;
        let d0 = dist_to_segment(req.dest, ball, target);
        if d0 >= keep {
            assert_eq!(dest, req.dest);
            continue;
        }
        // On the zone's border (within the sampling error) and no farther from the asked
        // destination than the border is: the nearest allowed point.
        assert!(
            (dist_to_segment(dest, ball, target) - keep).abs() < 2e-3,
            "{dest}"
        );
        assert!(
            (dest - req.dest).length() <= keep - d0 + 2e-3,
            "{dest} {}",
            req.dest
        );
    }
}

fn kickoff(by: Team) -> Scenario {
    let mut w = WorldSnapshot::new(0.0, Field::DIVISION_A);
    ball_at(&mut w, DVec2::ZERO);
    w.game = GameState::Kickoff { by };
    // Blue defends the negative half here (the default side).
    blue_robots(
        &mut w,
        &[
            (0, DVec2::new(0.2, 1.0), DVec2::new(-1.0, 0.0)),
            (1, DVec2::new(-0.3, 0.1), DVec2::ZERO),
            (2, DVec2::new(0.3, -2.0), DVec2::ZERO),
            (3, DVec2::new(-1.0, 0.0), DVec2::ZERO),
        ],
    );
    let kicker = if by == Team::Blue { Some(3) } else { None };
    let requests = vec![
        MoveRequest::new(0, DVec2::new(2.0, 1.0)),
        MoveRequest::new(1, DVec2::new(-0.2, 0.0)),
        MoveRequest::new(2, DVec2::new(3.0, -2.0)),
        if kicker.is_some() {
            MoveRequest::new(3, DVec2::new(-0.12, 0.0)).with_role(Role::Kicker)
        } else {
            MoveRequest::new(3, DVec2::new(-0.12, 0.0))
        },
    ];
    let circle = Field::DIVISION_A.center_circle_radius + R;
    Scenario {
        name: if by == Team::Blue {
            "kick-off (ours)"
        } else {
            "kick-off (theirs)"
        },
        world: w,
        requests,
        depth: Box::new(move |id, p| {
            if Some(id) == kicker {
                f64::NEG_INFINITY
            } else {
                (p.x + R).max(circle - p.length())
            }
        }),
        speed_limit: Box::new(|_| 3.0),
    }
}

#[test]
fn kickoff_keeps_our_robots_in_our_half_and_out_of_the_center_circle_but_our_kicker() {
    for by in [Team::Yellow, Team::Blue] {
        let sc = kickoff(by);
        let o = run(&sc, 3.0);
        report(&sc, &o);
        let p3 = o.final_pos.iter().find(|(id, _)| *id == 3).unwrap().1;
        if by == Team::Blue {
            assert!((p3 - DVec2::new(-0.12, 0.0)).length() < 0.02, "{p3}");
        } else {
            assert!(p3.length() >= 0.5 + R, "{p3}");
        }
    }
}

#[test]
fn opponent_free_kick_keeps_off_the_ball_ours_does_not() {
    let ball = DVec2::new(1.0, -1.0);
    let make = |by: Team| {
        let mut w = WorldSnapshot::new(0.0, Field::DIVISION_A);
        ball_at(&mut w, ball);
        w.game = GameState::FreeKick { by };
        blue_robots(
            &mut w,
            &[
                (0, DVec2::new(1.2, -1.0), DVec2::new(1.0, 0.0)),
                (1, DVec2::new(-0.5, -1.0), DVec2::new(2.0, 0.0)),
            ],
        );
        w
    };
    let requests = vec![
        MoveRequest::new(0, ball + DVec2::new(0.15, 0.0)),
        MoveRequest::new(1, ball + DVec2::new(-0.3, 0.0)),
    ];
    let sc = Scenario {
        name: "free kick (theirs)",
        world: make(Team::Yellow),
        requests: requests.clone(),
        depth: Box::new(move |_, p| 0.5 + R - (p - ball).length()),
        speed_limit: Box::new(|_| 3.0),
    };
    report(&sc, &run(&sc, 3.0));
    // Ours: play; robot 1 reaches its place 0.3 m from the ball.
    let ours = Scenario {
        name: "free kick (ours)",
        world: make(Team::Blue),
        requests,
        depth: Box::new(|_, _| f64::NEG_INFINITY),
        speed_limit: Box::new(|_| 3.0),
    };
    let o = run(&ours, 3.0);
    report(&ours, &o);
    let p1 = o.final_pos.iter().find(|(id, _)| *id == 1).unwrap().1;
    assert!(
        (p1 - (ball + DVec2::new(-0.3, 0.0))).length() < 0.02,
        "{p1}"
    );
}

/// Blue defends the positive half; `by` kicks. The ball lies 4 m before the goal it is
/// kicked towards.
fn penalty(by: Team) -> Scenario {
    let mut w = WorldSnapshot::new(0.0, Field::DIVISION_A);
    w.blue_on_positive_half = true;
    w.blue_goalkeeper = Some(5);
    // Towards the defending team's goal: +x when yellow kicks (at blue's goal).
    let towards = if by == Team::Yellow { 1.0 } else { -1.0 };
    let ball = DVec2::new(towards * 2.0, 0.5);
    ball_at(&mut w, ball);
    w.game = GameState::Penalty { by };
    blue_robots(
        &mut w,
        &[
            (0, DVec2::new(towards * 1.3, 0.8), DVec2::ZERO),
            (
                1,
                ball - DVec2::new(towards * 0.8, 0.8),
                DVec2::new(towards * 0.5, 0.0),
            ),
            (5, DVec2::new(5.5, 0.5), DVec2::ZERO),
        ],
    );
    let kicker = (by == Team::Blue).then_some(1);
    let keeper = (by == Team::Yellow).then_some(5);
    let requests = vec![
        MoveRequest::new(0, ball + DVec2::new(towards * 0.3, 0.3)),
        if kicker.is_some() {
            MoveRequest::new(1, ball - DVec2::new(towards * 0.12, 0.0)).with_role(Role::Kicker)
        } else {
            MoveRequest::new(1, ball - DVec2::new(towards * 0.12, 0.0))
        },
        MoveRequest::new(5, DVec2::new(5.0, 0.0)),
    ];
    let line = ball.x - towards * 1.0;
    let goal_x = 6.0; // blue's goal line
    Scenario {
        name: if by == Team::Blue {
            "penalty kick (ours)"
        } else {
            "penalty kick (theirs)"
        },
        world: w,
        requests,
        depth: Box::new(move |id, p| {
            if Some(id) == kicker {
                f64::NEG_INFINITY
            } else if Some(id) == keeper {
                // On its goal line: the robot's body touches it.
                (p.x - goal_x).abs() - R - 1e-9
            } else {
                towards * (p.x - line) + R
            }
        }),
        speed_limit: Box::new(|_| 3.0),
    }
}

#[test]
fn penalty_keeps_robots_behind_the_ball_and_the_keeper_on_its_goal_line() {
    for by in [Team::Yellow, Team::Blue] {
        let sc = penalty(by);
        let o = run(&sc, 3.0);
        report(&sc, &o);
    }
}

#[test]
fn breaks_stop_every_robot_unless_the_model_frees_them() {
    let mut w = WorldSnapshot::new(0.0, Field::DIVISION_A);
    w.game = GameState::Stopped;
    blue_robots(&mut w, &[(0, DVec2::new(1.0, 1.0), DVec2::new(2.0, 0.0))]);
    let req = [MoveRequest::new(0, DVec2::new(2.0, 1.0))];
    let mut planner = TeamPlanner::new(Team::Blue, TeamModel::default()).unwrap();
    assert_eq!(
        planner.plan(&w, &req)[0].result.as_ref().unwrap_err(),
        &TeamPlanError::Halted
    );
    let mut free = TeamModel::default();
    free.stopped_free_movement = true;
    let mut planner = TeamPlanner::new(Team::Blue, free).unwrap();
    let p = planner.plan(&w, &req)[0].result.clone().unwrap();
    assert!((p.trajectory.target() - DVec2::new(2.0, 1.0)).length() < 1e-6);
}

#[test]
fn play_and_stop_plan_exactly_as_before_the_rules() {
    // The states without zones add none: the obstacle set is the one of the same snapshot
    // in play, and the keeper id of the snapshot alone changes nothing else.
    let mut w = WorldSnapshot::new(0.0, Field::DIVISION_A);
    ball_at(&mut w, DVec2::new(0.5, 0.5));
    blue_robots(&mut w, &[(0, DVec2::new(1.0, 1.0), DVec2::new(1.0, 0.0))]);
    let model = TeamModel::default();
    for game in [GameState::Play, GameState::Stop] {
        w.game = game;
        let mut a = sslplan_planner::ObstacleSet::new();
        sslplan_planner::team::build_obstacles(&model, Team::Blue, &w, &[], &mut a);
        let mut with_roles = sslplan_planner::ObstacleSet::new();
        sslplan_planner::team::build_obstacles_with_roles(
            &model,
            Team::Blue,
            &w,
            &[],
            &sslplan_planner::team::Roles {
                placer: Some(0),
                kicker: Some(0),
                keeper: None,
            },
            &mut with_roles,
        );
        assert_eq!(a.len(), 3 + w.robots.len() + 1);
        assert_eq!(
            format!("{:?}", a.entries()),
            format!("{:?}", with_roles.entries())
        );
        assert!(!a
            .entries()
            .iter()
            .any(|e| matches!(e, sslplan_planner::ObstacleEntry::RuleZone(_))));
    }
}

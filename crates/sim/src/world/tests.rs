use super::*;
use sslplan_world::Division;

fn world(div: Division, n: u32) -> World {
    World::new(
        Field::of(div),
        RobotDynamics::default(),
        BallModel::default(),
    )
    .with_kickoff(n)
}

#[test]
fn kickoff_formation_is_on_own_half_without_overlap() {
    for (div, n) in [(Division::DivisionA, 11), (Division::DivisionB, 6)] {
        let s = world(div, n);
        assert_eq!(s.robots.len(), 2 * n as usize);
        for r in &s.robots {
            let own_half = match r.team {
                Team::Blue => r.pos.x < -0.5,
                Team::Yellow => r.pos.x > 0.5,
            };
            assert!(
                own_half && s.field().playing_area().contains(r.pos),
                "{r:?}"
            );
        }
        for i in 0..s.robots.len() {
            for j in i + 1..s.robots.len() {
                assert!((s.robots[i].pos - s.robots[j].pos).length() > 4.0 * ROBOT_RADIUS);
            }
        }
    }
}

#[test]
fn bounded_acceleration_and_watchdog() {
    let mut s = world(Division::DivisionB, 6);
    let start = s.robots[0].pos;
    let cmd = VelCommand::Global {
        vel: DVec2::new(0.0, 2.0),
        angular: 0.0,
    };
    // 0.2 s of acceleration at 6 m/s^2 towards 2 m/s: 1.2 m/s, 0.12 m.
    for _ in 0..200 {
        assert!(s.command(Team::Blue, 0, cmd));
        s.step(0.001);
    }
    let r = s.robots[0];
    assert!((r.vel.y - 1.2).abs() < 1e-9, "{:?}", r.vel);
    assert!((r.pos.y - start.y - 0.12).abs() < 1e-6);
    // Commands stop: during the 0.1 s watchdog it still accelerates (to 1.8 m/s, 0.15 m),
    // then brakes at 6 m/s^2 (1.8^2 / 12 = 0.27 m); one 1 ms step of slack.
    for _ in 0..600 {
        s.step(0.001);
    }
    assert!(s.robots[0].vel.length() < 1e-9);
    let moved = s.robots[0].pos.y - start.y;
    assert!((moved - 0.12 - 0.15 - 0.27).abs() < 5e-3, "{moved}");
    assert!(!s.command(Team::Blue, 99, cmd));
}

#[test]
fn head_on_collision_is_a_crash_and_robots_do_not_overlap() {
    let mut s = World::new(
        Field::DIVISION_B,
        RobotDynamics::default(),
        BallModel::default(),
    );
    s.add_robot(SimRobot::new(Team::Blue, 0, DVec2::new(-0.5, 0.0), 0.0));
    s.add_robot(SimRobot::new(Team::Yellow, 0, DVec2::new(0.5, 0.0), 0.0));
    s.set_ball(DVec2::new(0.0, 2.0), DVec2::ZERO);
    let go = |v: f64| VelCommand::Global {
        vel: DVec2::new(v, 0.0),
        angular: 0.0,
    };
    for _ in 0..300 {
        s.command(Team::Blue, 0, go(1.5));
        s.command(Team::Yellow, 0, go(-1.5));
        s.step(0.002);
        let d = (s.robots[0].pos - s.robots[1].pos).length();
        assert!(d > 2.0 * ROBOT_RADIUS - 0.02);
    }
    let st = s.contact_stats();
    assert_eq!(st.contacts, 1);
    assert_eq!(st.crashes, 1, "closing speed 3 m/s > 1.5");
    assert!((s.contact_log[0].closing_speed - 3.0).abs() < 0.1);
}

#[test]
fn constant_velocity_robots_bounce_and_are_not_pushed() {
    let mut s = World::new(
        Field::DIVISION_B,
        RobotDynamics::default(),
        BallModel::default(),
    );
    let mut r = SimRobot::new(Team::Yellow, 1, DVec2::new(0.0, 0.0), 0.0);
    r.vel = DVec2::new(1.0, 0.0);
    r.constant_velocity = true;
    s.add_robot(r);
    // The center reaches 4.5 - 0.09 m at t = 4.41 s and comes back: x(6) = 2 * 4.41 - 6.
    for _ in 0..600 {
        s.step(0.01);
    }
    let play = Field::DIVISION_B.playing_area().max.x - ROBOT_RADIUS;
    assert!(
        (s.robots[0].pos.x - (2.0 * play - 6.0)).abs() < 1e-6,
        "{:?}",
        s.robots[0]
    );
    assert!((s.robots[0].vel.x + 1.0).abs() < 1e-12);
}

#[test]
fn ball_rolls_on_the_two_phase_model() {
    let mut s = world(Division::DivisionB, 6);
    s.set_ball(DVec2::new(0.0, 1.0), DVec2::new(2.0, 0.0));
    for _ in 0..100 {
        s.step(0.01);
    }
    // Independent check: slide from 2 to 10/7 m/s at 3.6 m/s^2 takes 0.1587 s and covers
    // (4 - 100/49)/7.2 m; then rolling at 0.4 m/s^2 for the rest of the second.
    let vs = 2.0 * 5.0 / 7.0;
    let ts = (2.0 - vs) / 3.6;
    let tr = 1.0 - ts;
    let x = (4.0 - vs * vs) / 7.2 + vs * tr - 0.2 * tr * tr;
    assert!((s.ball_pos.x - x).abs() < 1e-6, "{} vs {x}", s.ball_pos.x);
}

//! The simulator's motion against independent computations: bouncing opponents, the rolling
//! ball, reaching, determinism, noise and delay.

use glam::DVec2;
use sslplan_sim::scenario::{BallSetup, Motion, RobotSetup, Scenario, Side, DEFAULT_LIMITS};
use sslplan_sim::sim::{Noise, REACH_DISTANCE};
use sslplan_sim::{Sim, SimConfig};
use sslplan_world::Field;

fn planned(id: u32, start: DVec2, dest: DVec2) -> RobotSetup {
    RobotSetup {
        id,
        side: Side::Own,
        start,
        start_vel: DVec2::ZERO,
        motion: Motion::Planned {
            dest,
            limits: DEFAULT_LIMITS,
        },
    }
}

fn scenario(robots: Vec<RobotSetup>, ball: Option<BallSetup>) -> Scenario {
    let s = Scenario {
        field: Field::DIVISION_A,
        defense_areas: true,
        robots,
        ball,
        time_limit_s: 30.0,
    };
    s.validate().unwrap();
    s
}

/// Position on [lo, hi] of a point moving with constant speed that reflects at both ends:
/// unfold the motion onto a line and fold it back (a triangle wave).
fn folded(x0: f64, v: f64, t: f64, lo: f64, hi: f64) -> f64 {
    let len = hi - lo;
    let u = (x0 - lo + v * t).rem_euclid(2.0 * len);
    if u <= len {
        lo + u
    } else {
        hi - (u - len)
    }
}

#[test]
fn opponents_move_straight_and_bounce_off_the_field_lines() {
    let opp = RobotSetup {
        id: 3,
        side: Side::Opponent,
        start: DVec2::new(4.0, 3.0),
        start_vel: DVec2::new(2.5, 1.5),
        motion: Motion::ConstantVelocity,
    };
    // The planned robot stays at its place far away (its destination is its start).
    let s = scenario(
        vec![
            planned(0, DVec2::new(-5.0, -4.0), DVec2::new(-5.0, -4.0)),
            opp,
        ],
        None,
    );
    let mut sim = Sim::new(&s, SimConfig::default(), 1);
    // Allowed band of the center: field lines minus the robot radius.
    let (xlo, xhi) = (-6.0 + 0.09, 6.0 - 0.09);
    let (ylo, yhi) = (-4.5 + 0.09, 4.5 - 0.09);
    for tick in 1..=600 {
        sim.step();
        let t = tick as f64 * 0.01;
        let p = sim.bodies()[1].pos;
        let ex = folded(4.0, 2.5, t, xlo, xhi);
        let ey = folded(3.0, 1.5, t, ylo, yhi);
        assert!(
            (p - DVec2::new(ex, ey)).length() < 1e-6,
            "t = {t}: {p:?} vs ({ex}, {ey})"
        );
    }
}

#[test]
fn the_ball_rolls_on_the_two_phase_model() {
    let s = scenario(
        vec![planned(0, DVec2::new(-5.0, -4.0), DVec2::new(-5.0, -4.0))],
        Some(BallSetup {
            pos: DVec2::new(-2.0, 0.0),
            vel: DVec2::new(0.0, 1.4),
        }),
    );
    let mut sim = Sim::new(&s, SimConfig::default(), 1);
    // Independent: slide at 3.6 m/s^2 from 1.4 down to 1.0 m/s (5/7), then roll at 0.4.
    let (v0, vs, a_s, a_r) = (1.4, 1.0, 3.6, 0.4);
    let t_s = (v0 - vs) / a_s;
    let d_s = v0 * t_s - 0.5 * a_s * t_s * t_s;
    let dist = |t: f64| {
        if t <= t_s {
            v0 * t - 0.5 * a_s * t * t
        } else {
            let tr = (t - t_s).min(vs / a_r);
            d_s + vs * tr - 0.5 * a_r * tr * tr
        }
    };
    for tick in 1..=400 {
        sim.step();
        let t = tick as f64 * 0.01;
        let b = sim.ball_pos().unwrap();
        assert!((b.x + 2.0).abs() < 1e-12);
        assert!(
            (b.y - dist(t)).abs() < 1e-9,
            "t = {t}: {} vs {}",
            b.y,
            dist(t)
        );
    }
}

#[test]
fn a_free_robot_reaches_in_the_bang_bang_time() {
    let s = scenario(
        vec![planned(0, DVec2::new(-1.0, 0.0), DVec2::new(1.0, 0.0))],
        None,
    );
    let r = Sim::new(&s, SimConfig::default(), 1).run(|_| {});
    // Independent: 2 m at 3 m/s^2 without reaching 3 m/s is a triangle of 2 sqrt(2/3) s. The
    // robot counts as arrived once the speed is below 0.1 m/s, i.e. 0.1/3 s before the end.
    let t_end = 2.0 * (2.0f64 / 3.0).sqrt();
    let t_reach = r.reach_time().unwrap();
    assert!(
        t_reach >= t_end - 0.1 / 3.0 - 1e-9 && t_reach <= t_end - 0.1 / 3.0 + 0.0101,
        "{t_reach} vs {t_end}"
    );
    assert_eq!(r.events.contacts, 0);
    // The path is along the x axis and ends at the destination.
    let p = r.paths[0].last().unwrap();
    assert!((*p - DVec2::new(1.0, 0.0)).length() < REACH_DISTANCE);
    assert!(r.paths[0].iter().all(|p| p.y.abs() < 1e-9));
}

#[test]
fn runs_are_deterministic_per_seed() {
    let s = sslplan_sim::scenario::random(5);
    let config = SimConfig {
        noise: Some(Noise {
            pos_sigma: 0.01,
            vel_sigma: 0.05,
        }),
        ..SimConfig::default()
    };
    let a = Sim::new(&s, config, 9).run(|_| {});
    let b = Sim::new(&s, config, 9).run(|_| {});
    assert_eq!(a.reach_times, b.reach_times);
    assert_eq!(a.paths, b.paths);
    assert_eq!(a.events, b.events);
    assert_eq!(a.calls.trajectories, b.calls.trajectories);
    let c = Sim::new(&s, config, 10).run(|_| {});
    assert_ne!(a.paths, c.paths, "noise must depend on the seed");
}

#[test]
fn noise_and_delay_exercise_the_state_reset_and_still_arrive() {
    let s = scenario(
        vec![planned(0, DVec2::new(-4.0, -2.0), DVec2::new(2.0, 3.0))],
        None,
    );
    let exact = Sim::new(&s, SimConfig::default(), 3).run(|_| {});
    let config = SimConfig {
        noise: Some(Noise {
            pos_sigma: 0.06,
            vel_sigma: 0.2,
        }),
        execution_delay: true,
        ..SimConfig::default()
    };
    let noisy = Sim::new(&s, config, 3).run(|_| {});
    assert!(noisy.all_reached(), "{:?}", noisy.final_distance);
    // Without noise the assumed state never leaves the executed one after the first call.
    assert!(
        exact.calls.state_resets <= 1,
        "{}",
        exact.calls.state_resets
    );
    assert!(
        noisy.calls.state_resets > 1,
        "noise above the thresholds must reset the state sometimes"
    );
    // Delay: the executed path still starts at the start and moves continuously.
    for w in noisy.paths[0].windows(2) {
        assert!((w[1] - w[0]).length() <= 0.035);
    }
}

#[test]
fn two_small_teams_cross_and_reach() {
    for seed in 0..4 {
        let s = sslplan_sim::scenario::rows(seed, 3);
        let r = Sim::new(&s, SimConfig::default(), seed).run(|_| {});
        assert_eq!(r.reach_times.len(), 6);
        assert!(r.all_reached(), "seed {seed}: {:?}", r.final_distance);
    }
}

#[test]
fn two_small_teams_cross_without_crashes() {
    for seed in 0..4 {
        let s = sslplan_sim::scenario::rows(seed, 3);
        let r = Sim::new(&s, SimConfig::default(), seed).run(|_| {});
        assert_eq!(r.events.bot_crashes, 0, "seed {seed}");
    }
}

/// The simulator's team model before the defaults of `SimConfig` (the planner's opponent
/// model for moving robots too, its own-robot margin, the priority map, safety verdicts
/// ignored).
fn planner_default_team_model() -> SimConfig {
    let mut team = sslplan_planner::TeamModel::default();
    team.opponent.moving_horizon = team.opponent.horizon;
    team.own_planned_margin = sslplan_planner::OwnRobotObstacle::DEFAULT_MARGIN_BASE;
    team.priority_map = true;
    SimConfig {
        apply_safety: false,
        team,
        ..SimConfig::default()
    }
}

#[test]
fn rows_like_crossing_of_eight_per_team_has_no_bot_crash() {
    let mut crashes_before = 0;
    for seed in 0..3 {
        let s = sslplan_sim::scenario::rows(seed, 8);
        let r = Sim::new(&s, SimConfig::default(), seed).run(|_| {});
        assert!(r.all_reached(), "seed {seed}: {:?}", r.final_distance);
        assert_eq!(r.events.bot_crashes, 0, "seed {seed}: {:?}", r.events);
        let before = Sim::new(&s, planner_default_team_model(), seed).run(|_| {});
        crashes_before += before.events.bot_crashes;
    }
    // The crossing is hard enough to tell the models apart.
    assert!(crashes_before > 0, "the old team model crashed too");
}

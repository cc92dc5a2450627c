use super::*;
use sslplan_sim::scenario::{RobotSetup, DEFAULT_LIMITS};
use sslplan_world::Field;

/// A loop calibrated for no latency (the ideal profile's).
const NO_LATENCY: Latency = Latency {
    vision: 0.0,
    command: 0.0,
};

/// The realistic profile, the loop at its default calibration.
fn realistic() -> (Realism, Latency) {
    (Realism::REALISTIC, Latency::default())
}

fn one_robot(dest: DVec2) -> Scenario {
    Scenario {
        field: Field::DIVISION_B,
        defense_areas: false,
        robots: vec![RobotSetup {
            id: 0,
            side: Side::Own,
            start: DVec2::new(-2.0, 0.0),
            start_vel: DVec2::ZERO,
            motion: Motion::Planned {
                dest,
                limits: DEFAULT_LIMITS,
            },
        }],
        ball: None,
        time_limit_s: 10.0,
        allow_start_overlap: false,
    }
}

#[test]
fn a_robot_reaches_in_both_profiles_and_the_realistic_loop_loses_commands() {
    let s = one_robot(DVec2::new(1.0, 1.0));
    let ideal = run_closed(&s, &SimConfig::default(), (Realism::IDEAL, NO_LATENCY), 1);
    let t_ideal = ideal
        .result
        .reach_time()
        .expect("reached in the ideal profile");
    // 3.16 m at 3 m/s and 3 m/s^2: at least the bang-bang time 2 sqrt(d / a) = 2.05 s.
    assert!(t_ideal > 2.0 && t_ideal < 4.0, "{t_ideal}");
    assert_eq!(ideal.commands_lost, 0);
    assert!(ideal.commands > 50);
    let real = run_closed(&s, &SimConfig::default(), realistic(), 1);
    let t_real = real
        .result
        .reach_time()
        .expect("reached in the realistic profile");
    assert!(t_real > 2.0 && t_real < 5.0, "{t_real}");
    assert!(real.commands_lost > 0 && real.commands_lost < real.commands / 10);
    // Without noise and delay the filter sees the truth; with them, compensated, it errs by
    // the noise and the acceleration over the 40 ms delay (6 m/s^2: 5 mm) at most.
    let fi = Spread::of(ideal.filter_m.clone());
    let f = Spread::of(real.filter_m.clone());
    assert!(fi.median < 1e-3, "{fi:?}");
    assert!(f.median > fi.median && f.max < 0.03, "{f:?}");
    let (ti, tr) = (Spread::of(ideal.tracking_m), Spread::of(real.tracking_m));
    assert!(ti.median < 0.03 && tr.median < 0.03, "{ti:?} {tr:?}");
    assert_eq!(real.result.events.contacts, 0);
}

#[test]
fn runs_are_reproducible_from_the_seed() {
    let s = one_robot(DVec2::new(0.0, 2.0));
    let a = run_closed(&s, &SimConfig::default(), realistic(), 5);
    let b = run_closed(&s, &SimConfig::default(), realistic(), 5);
    assert_eq!(a.result.paths, b.result.paths);
    assert_eq!(a.commands_lost, b.commands_lost);
}

#[test]
fn latency_compensation_removes_the_filter_lag() {
    // 40 ms of vision delay at up to 3 m/s: uncompensated, the filter lags about 0.1 m at
    // speed (the distance driven during the delay, computed here from the profile).
    let s = one_robot(DVec2::new(2.0, 2.0));
    let cfg = SimConfig::default();
    let lagging = run_closed(&s, &cfg, (Realism::REALISTIC, NO_LATENCY), 3);
    let compensated = run_closed(&s, &cfg, realistic(), 3);
    let (l, c) = (
        Spread::of(lagging.filter_m.clone()),
        Spread::of(compensated.filter_m.clone()),
    );
    let lag_at_speed = Realism::REALISTIC.total_delay_s() * DEFAULT_LIMITS.vmax;
    assert!(l.p99 > 0.7 * lag_at_speed, "{l:?}");
    assert!(c.p99 < 0.15 * lag_at_speed, "{c:?} {l:?}");
    let (tl, tc) = (
        Spread::of(lagging.tracking_m.clone()),
        Spread::of(compensated.tracking_m.clone()),
    );
    assert!(tc.median < 0.5 * tl.median, "{tc:?} {tl:?}");
    let reach = |r: &ClosedRun| r.result.reach_time().expect("reached");
    assert!(reach(&compensated) <= reach(&lagging) + 0.05);
}

/// Eleven per team on one touch line as the ER-Force simulator starts them (blue at
/// x = +2.8 ... +5.8, yellow at -2.8 ... -5.8), each sent to `rows` across the field.
fn touch_line() -> Scenario {
    use crate::control::{rows_targets, rows_x};
    let field = Field::DIVISION_A;
    let y = -field.width / 2.0 + 0.3;
    let ids: Vec<u32> = (0..11).collect();
    let mut robots = Vec::new();
    for (side, sign) in [(Side::Own, 1.0), (Side::Opponent, -1.0)] {
        let team = team_of(side);
        let centroid = |s: f64| Some(DVec2::new(s * 4.3, y));
        let x = rows_x(team, centroid(sign), centroid(-sign));
        let dests = rows_targets(x, &field, &ids);
        for &id in &ids {
            robots.push(RobotSetup {
                id,
                side,
                start: DVec2::new(sign * (2.8 + 0.3 * f64::from(id)), y),
                start_vel: DVec2::ZERO,
                motion: Motion::Planned {
                    dest: dests[&id].pos(),
                    limits: DEFAULT_LIMITS,
                },
            });
        }
    }
    Scenario {
        field,
        defense_areas: false,
        robots,
        ball: None,
        time_limit_s: 15.0,
        allow_start_overlap: false,
    }
}

#[test]
fn rows_cross_from_one_touch_line_without_bot_crashes() {
    let s = touch_line();
    for seed in 0..12 {
        let run = run_closed(&s, &SimConfig::default(), realistic(), seed);
        let r = &run.result;
        let (blue, yellow): (Vec<_>, Vec<_>) = r
            .paths
            .iter()
            .zip(&s.robots)
            .partition(|(_, b)| b.side == Side::Own);
        let mut min_distance = f64::INFINITY;
        for (pb, _) in &blue {
            for (py, _) in &yellow {
                for (a, b) in pb.iter().zip(py.iter()) {
                    min_distance = min_distance.min((*a - *b).length());
                }
            }
        }
        eprintln!(
            "touch line seed {seed}: reached {}/{}, min blue-yellow {min_distance:.3} m, \
             contacts {}, bot crashes {}",
            r.reach_times.iter().filter(|t| t.is_some()).count(),
            r.reach_times.len(),
            r.events.contacts,
            r.events.bot_crashes
        );
        assert!(
            min_distance < 0.5,
            "the teams never came close: {min_distance}"
        );
        assert!(r.reach_times.iter().all(Option::is_some), "seed {seed}");
        // Issue 17's target, 0 bot crashes: seeds 0-2 since the moving-opponent brake
        // (before it 1/1/1, and 2/1/0 before the priority order), seeds 0-11 (and 0-23)
        // since the near-miss brake (seed 6 had a head-on meeting at the center line).
        assert!(
            r.events.bot_crashes == 0,
            "seed {seed}: {:?}",
            run.contact_log
        );
    }
}

/// Issue 10's target: `rows` (seeds 0-29) without bot crashes in the realistic closed loop.
/// The seeds that had one before the drive-limited prediction of our robots and the
/// near-miss brake: seed 1 (blue 12 into a braking yellow 14 at 1.8 m/s) and seed 9 (yellow
/// 12, predicted at rest at once after an emergency brake, slid on into yellow 10).
#[test]
fn rows_seeds_that_crashed_in_the_closed_loop_do_not() {
    for seed in [1, 9] {
        let s = sslplan_sim::scenario::rows(seed, 16);
        let run = run_closed(&s, &SimConfig::default(), realistic(), seed);
        let r = &run.result;
        assert!(r.reach_times.iter().all(Option::is_some), "seed {seed}");
        assert_eq!(
            r.events.bot_crashes, 0,
            "seed {seed}: {:?}",
            run.contact_log
        );
    }
}

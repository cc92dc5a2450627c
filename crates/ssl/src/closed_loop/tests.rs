use super::*;
use sslplan_sim::scenario::{RobotSetup, DEFAULT_LIMITS};
use sslplan_world::Field;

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
    let ideal = run_closed(&s, &SimConfig::default(), Realism::IDEAL, 1);
    let t_ideal = ideal
        .result
        .reach_time()
        .expect("reached in the ideal profile");
    // 3.16 m at 3 m/s and 3 m/s^2: at least the bang-bang time 2 sqrt(d / a) = 2.05 s.
    assert!(t_ideal > 2.0 && t_ideal < 4.0, "{t_ideal}");
    assert_eq!(ideal.commands_lost, 0);
    assert!(ideal.commands > 50);
    let real = run_closed(&s, &SimConfig::default(), Realism::REALISTIC, 1);
    let t_real = real
        .result
        .reach_time()
        .expect("reached in the realistic profile");
    assert!(t_real > 2.0 && t_real < 5.0, "{t_real}");
    assert!(real.commands_lost > 0 && real.commands_lost < real.commands / 10);
    // Without noise and delay the filter sees the truth; with them it errs by the distance
    // driven during the 40 ms delay at most (3 m/s: 0.12 m) plus the noise.
    let fi = Spread::of(ideal.filter_m.clone());
    let f = Spread::of(real.filter_m.clone());
    assert!(fi.median < 1e-3, "{fi:?}");
    assert!(f.median > fi.median && f.max < 0.15, "{f:?}");
    let (ti, tr) = (Spread::of(ideal.tracking_m), Spread::of(real.tracking_m));
    assert!(ti.median <= tr.median, "{ti:?} {tr:?}");
    assert_eq!(real.result.events.contacts, 0);
}

#[test]
fn runs_are_reproducible_from_the_seed() {
    let s = one_robot(DVec2::new(0.0, 2.0));
    let a = run_closed(&s, &SimConfig::default(), Realism::REALISTIC, 5);
    let b = run_closed(&s, &SimConfig::default(), Realism::REALISTIC, 5);
    assert_eq!(a.result.paths, b.result.paths);
    assert_eq!(a.commands_lost, b.commands_lost);
}

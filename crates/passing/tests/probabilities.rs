//! rel, p_angle, p_dist, p_pass and s_rgoal on hand-computed points and against independent
//! computations written here.

use proptest::prelude::*;
use sslplan_passing::{rel, PassMode, Rater, RatingParams, BLOCK_RADIUS};
use sslplan_world::{DVec2, Field};

const EPS: f64 = 1e-9;

fn rater(origin: DVec2, opponents: &[DVec2], params: RatingParams) -> Rater {
    let opp: Vec<(DVec2, DVec2)> = opponents.iter().map(|&p| (p, DVec2::ZERO)).collect();
    Rater::from_parts(Field::DIVISION_A, origin, &opp, params).unwrap()
}

fn v(x: f64, y: f64) -> DVec2 {
    DVec2::new(x, y)
}

#[test]
fn rel_at_and_between_bounds() {
    assert_eq!(rel(2.0, 2.0, 6.0), 0.0);
    assert_eq!(rel(6.0, 2.0, 6.0), 1.0);
    assert_eq!(rel(1.0, 2.0, 6.0), 0.0);
    assert_eq!(rel(7.0, 2.0, 6.0), 1.0);
    assert!((rel(3.0, 2.0, 6.0) - 0.25).abs() < EPS);
    assert!((rel(5.0, 2.0, 6.0) - 0.75).abs() < EPS);
    // degenerate and NaN inputs stay in [0, 1]
    assert_eq!(rel(1.0, 1.0, 1.0), 1.0);
    assert_eq!(rel(0.5, 1.0, 1.0), 0.0);
    assert_eq!(rel(f64::NAN, 0.0, 1.0), 0.0);
}

proptest! {
    #[test]
    fn rel_is_the_clamped_affine_ramp(min in -10.0..10.0f64, width in 0.01..10.0f64, t in -1.0..2.0f64) {
        let max = min + width;
        let x = min + t * width;
        let want = t.clamp(0.0, 1.0);
        prop_assert!((rel(x, min, max) - want).abs() < 1e-9);
    }
}

#[test]
fn p_angle_at_hand_computed_points() {
    let r = rater(v(0.0, 0.0), &[], RatingParams::default());
    // (3, 3): back to the origin (-3, -3), to the goal (3, -3): 90 deg
    let want = 1.0 - (90.0 - 45.0) / (100.0 - 45.0);
    assert!((r.rate(v(3.0, 3.0)).p_angle - want).abs() < 1e-9);
    // (3, 0) lies between ball and goal: 180 deg, no redirect
    assert_eq!(r.rate(v(3.0, 0.0)).p_angle, 0.0);
    assert_eq!(r.rate(v(3.0, 0.0)).s_rgoal, 0.0);
    // (6, 3): cos alpha = 9 / (sqrt(45) * 3), alpha = 63.4349... deg
    let alpha = (9.0 / (45f64.sqrt() * 3.0)).acos().to_degrees();
    assert!((alpha - 63.434_948_822_922).abs() < 1e-9);
    let want = 1.0 - (alpha - 45.0) / 55.0;
    assert!((r.rate(v(6.0, 3.0)).p_angle - want).abs() < 1e-9);
    // behind the origin, looking at the goal over the ball: alpha = 0 -> 1
    assert_eq!(r.rate(v(-2.0, 0.0)).p_angle, 1.0);
}

#[test]
fn p_dist_at_hand_computed_points() {
    let r = rater(v(0.0, 0.0), &[], RatingParams::default());
    // (3, 4): pass 5 m, shot to (6, 0) 5 m
    let x = r.rate(v(3.0, 4.0));
    assert!((x.p_dist_goal - (1.0 - 10.0 / 12.0)).abs() < 1e-9);
    assert!((x.p_dist_pass - (1.0 - 5.0 / 9.0)).abs() < 1e-9);
    // from a far corner the total distance exceeds 12 m
    let r = rater(v(-5.5, 4.0), &[], RatingParams::default());
    assert_eq!(r.rate(v(5.0, -4.0)).p_dist_goal, 0.0);
    assert_eq!(r.rate(v(5.0, -4.0)).s_rgoal, 0.0);
}

#[test]
fn p_pass_on_constructed_situations() {
    let o = v(0.0, 0.0);
    let t = v(4.0, 0.0);
    let p = RatingParams::default();
    // none
    assert_eq!(rater(o, &[], p).rate(t).p_pass, 1.0);
    // an opponent on the line
    assert_eq!(rater(o, &[v(2.0, 0.0)], p).rate(t).p_pass, 0.0);
    // 0.5 m free corridor beside the line
    let x = rater(o, &[v(2.0, 0.5 + BLOCK_RADIUS)], p).rate(t);
    assert!((x.p_pass - 0.5).abs() < 1e-9);
    // 1 m behind the target: the segment ends there
    let x = rater(o, &[v(5.0, 0.0)], p).rate(t);
    assert!((x.p_pass - (1.0 - BLOCK_RADIUS)).abs() < 1e-9);
    // right next to the passer: ignored
    assert_eq!(rater(o, &[v(0.2, 0.0)], p).rate(t).p_pass, 1.0);
    // w_min shifts the ramp
    let p2 = RatingParams {
        w_min: 0.25,
        w_max: 0.75,
        ..p
    };
    let x = rater(o, &[v(2.0, 0.5 + BLOCK_RADIUS)], p2).rate(t);
    assert!((x.p_pass - 0.5).abs() < 1e-9);
}

/// Distance from `p` to the segment a-b by dense sampling (independent of the code).
fn sampled_segment_distance(a: DVec2, b: DVec2, p: DVec2) -> f64 {
    let n = 4000;
    (0..=n)
        .map(|k| (a + (b - a) * (k as f64 / n as f64) - p).length())
        .fold(f64::INFINITY, f64::min)
}

fn pos() -> impl Strategy<Value = DVec2> {
    (-5.9..5.9f64, -4.4..4.4f64).prop_map(|(x, y)| DVec2::new(x, y))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn p_pass_matches_sampled_corridor(origin in pos(), target in pos(),
                                       opps in prop::collection::vec(pos(), 0..6)) {
        let p = RatingParams::default();
        let got = rater(origin, &opps, p).rate(target).p_pass;
        let w = opps
            .iter()
            .filter(|&&c| (c - origin).length() >= p.ignore_radius)
            .map(|&c| sampled_segment_distance(origin, target, c) - BLOCK_RADIUS)
            .fold(f64::INFINITY, f64::min);
        let want = if w.is_infinite() { 1.0 } else { w.clamp(0.0, 1.0) };
        // sampling error: half a step of a <= 15 m segment
        prop_assert!((got - want).abs() < 2e-3, "got {got} want {want}");
    }

    #[test]
    fn moving_an_opponent_away_never_lowers_p_pass(origin in pos(), target in pos(), c in pos(),
                                                   others in prop::collection::vec(pos(), 0..4),
                                                   k in 1.0..3.0f64, reach in any::<bool>()) {
        let p = RatingParams {
            pass_mode: if reach { PassMode::ReachTime } else { PassMode::Corridor },
            ..RatingParams::default()
        };
        // (opponents inside the ignore radius are not counted at all; moving one out of it
        // makes it count, so start outside)
        prop_assume!((c - origin).length() >= p.ignore_radius);
        // move away from the nearest point of the segment (computed here by projection)
        let s = target - origin;
        let t = if s.length_squared() > 0.0 { ((c - origin).dot(s) / s.length_squared()).clamp(0.0, 1.0) } else { 0.0 };
        let near = origin + s * t;
        let moved = near + (c - near) * k;
        let mut before = others.clone();
        before.push(c);
        let mut after = others;
        after.push(moved);
        let a = rater(origin, &before, p).rate(target).p_pass;
        let b = rater(origin, &after, p).rate(target).p_pass;
        prop_assert!(b >= a - 1e-12, "before {a} after {b}");
    }

    #[test]
    fn scores_match_independent_formulas(origin in pos(), target in pos(),
                                         opps in prop::collection::vec(pos(), 0..5)) {
        let p = RatingParams::default();
        let got = rater(origin, &opps, p).rate(target);
        let goal = DVec2::new(6.0, 0.0);
        let a = origin - target;
        let b = goal - target;
        let alpha = (a.perp_dot(b)).atan2(a.dot(b)).abs().to_degrees();
        let p_angle = 1.0 - ((alpha - 45.0) / 55.0).clamp(0.0, 1.0);
        let d = a.length() + b.length();
        let p_dist_goal = 1.0 - (d / 12.0).min(1.0);
        let p_dist_pass = 1.0 - (a.length() / 9.0).min(1.0);
        prop_assert!((got.p_angle - p_angle).abs() < 1e-7);
        prop_assert!((got.p_dist_goal - p_dist_goal).abs() < 1e-9);
        prop_assert!((got.p_dist_pass - p_dist_pass).abs() < 1e-9);
        let s_rgoal = p_angle * p_dist_goal * got.p_goal.max(0.75) * got.p_pass.max(0.75);
        prop_assert!((got.s_rgoal - s_rgoal).abs() < 1e-7);
        prop_assert!((got.s_pass - got.p_pass * p_dist_pass).abs() < 1e-12);
        if alpha > 100.0 + 1e-6 || d > 12.0 {
            prop_assert_eq!(got.s_rgoal, 0.0);
        }
        for x in [got.p_angle, got.p_dist_goal, got.p_dist_pass, got.p_pass, got.p_goal, got.s_rgoal, got.s_pass] {
            prop_assert!((0.0..=1.0).contains(&x));
        }
    }

    #[test]
    fn s_rgoal_is_zero_beyond_alpha_max(alpha_max in 50.0..170.0f64, target in pos()) {
        let origin = DVec2::new(0.0, 0.5);
        let p = RatingParams { alpha_max_deg: alpha_max, ..RatingParams::default() };
        let got = rater(origin, &[], p).rate(target);
        let a = origin - target;
        let b = DVec2::new(6.0, 0.0) - target;
        let alpha = a.perp_dot(b).atan2(a.dot(b)).abs().to_degrees();
        if alpha > alpha_max + 1e-6 {
            prop_assert_eq!(got.s_rgoal, 0.0);
        } else if alpha < alpha_max - 1e-6 && got.p_dist_goal > 0.0 {
            prop_assert!(got.s_rgoal > 0.0);
        }
    }
}

#[test]
fn non_finite_targets_rate_zero() {
    let r = rater(v(0.0, 0.0), &[v(1.0, 1.0)], RatingParams::default());
    for t in [v(f64::NAN, 0.0), v(0.0, f64::INFINITY)] {
        let x = r.rate(t);
        assert_eq!(x.s_rgoal, 0.0);
        assert_eq!(x.s_pass, 0.0);
    }
}

#[test]
fn reach_time_mode_with_a_ball_stopping_at_the_target() {
    // receive_speed 0: the ball just reaches the target, no rounding turns that into
    // "never arrives"; p_pass is continuous in receive_speed
    let mode = |receive_speed| RatingParams {
        pass_mode: PassMode::ReachTime,
        receive_speed,
        ..RatingParams::default()
    };
    let far = [v(-5.8, -4.3)];
    for t in [v(0.5, 0.0), v(0.4, -0.6), v(1.0, 0.3)] {
        let at_zero = rater(v(0.0, 0.0), &far, mode(0.0)).rate(t).p_pass;
        let slow = rater(v(0.0, 0.0), &far, mode(0.01)).rate(t).p_pass;
        assert!((at_zero - slow).abs() < 0.05, "{t}: {at_zero} vs {slow}");
    }
    assert_eq!(
        rater(v(0.0, 0.0), &far, mode(0.0)).rate(v(0.5, 0.0)).p_pass,
        1.0
    );
    // an opponent standing on the target always wins
    let t = v(2.0, 1.0);
    assert_eq!(rater(v(0.0, 0.0), &[t], mode(0.0)).rate(t).p_pass, 0.0);
}

#[test]
fn reach_time_mode_sees_a_fast_opponent_the_corridor_misses() {
    // an opponent 1.5 m beside the middle of a long pass: the corridor says free,
    // but it has several seconds to get there while the slow ball rolls past
    let o = v(-4.0, 0.0);
    let t = v(4.0, 0.0);
    let c = v(0.0, 1.5);
    let corridor = rater(o, &[c], RatingParams::default()).rate(t).p_pass;
    let reach = rater(
        o,
        &[c],
        RatingParams {
            pass_mode: PassMode::ReachTime,
            receive_speed: 0.5,
            ..RatingParams::default()
        },
    )
    .rate(t)
    .p_pass;
    assert_eq!(corridor, 1.0);
    assert!(reach < 0.5, "reach-time p_pass {reach}");
}

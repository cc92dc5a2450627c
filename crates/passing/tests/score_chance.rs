//! p_goal against constructed situations and a brute-force ray sampler written here.

use proptest::prelude::*;
use sslplan_passing::{free_goal_angle, p_goal, GoalLine, BLOCK_RADIUS};
use sslplan_world::{DVec2, Field};

fn goal() -> GoalLine {
    GoalLine::opponent_goal(&Field::DIVISION_A)
}

/// Distance from `p` to segment a-b (projection, written here).
fn seg_dist(a: DVec2, b: DVec2, p: DVec2) -> f64 {
    let s = b - a;
    let t = ((p - a).dot(s) / s.length_squared()).clamp(0.0, 1.0);
    (a + s * t - p).length()
}

/// Widest free angle by shooting `n` rays at evenly spaced goal points.
fn brute_free_angle(target: DVec2, g: &GoalLine, blockers: &[DVec2], r: f64, n: usize) -> f64 {
    let point = |k: usize| DVec2::new(g.x, g.y_lo + (g.y_hi - g.y_lo) * k as f64 / n as f64);
    let free = |k: usize| blockers.iter().all(|&c| seg_dist(target, point(k), c) >= r);
    let angle = |k1: usize, k2: usize| {
        let a = point(k1) - target;
        let b = point(k2) - target;
        a.perp_dot(b).atan2(a.dot(b))
    };
    let mut best = 0.0f64;
    let mut start: Option<usize> = None;
    for k in 0..=n {
        match (free(k), start) {
            (true, None) => start = Some(k),
            (false, Some(s)) => {
                best = best.max(angle(s, k - 1));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        best = best.max(angle(s, n));
    }
    best
}

#[test]
fn no_opponents_sees_the_whole_goal() {
    let t = DVec2::new(3.0, 0.0);
    let want = 2.0 * (0.9f64 / 3.0).atan();
    assert!((free_goal_angle(t, &goal(), &[], BLOCK_RADIUS) - want).abs() < 1e-12);
    assert_eq!(p_goal(t, &goal(), &[], BLOCK_RADIUS, 0.2), 1.0);
    // far away the whole goal is narrower than 0.2 rad
    let t = DVec2::new(-5.0, 0.0);
    let want = 2.0 * (0.9f64 / 11.0).atan() / 0.2;
    assert!((p_goal(t, &goal(), &[], BLOCK_RADIUS, 0.2) - want).abs() < 1e-9);
}

#[test]
fn one_opponent_covering_half_the_goal() {
    // from (0, 0) an opponent touching the x axis at x = 0.5 hides everything above y = 0
    let t = DVec2::new(0.0, 0.0);
    let c = DVec2::new(0.5, BLOCK_RADIUS);
    let want = (0.9f64 / 6.0).atan();
    let got = free_goal_angle(t, &goal(), &[c], BLOCK_RADIUS);
    assert!((got - want).abs() < 1e-9, "got {got} want {want}");
    assert!((p_goal(t, &goal(), &[c], BLOCK_RADIUS, 0.2) - want / 0.2).abs() < 1e-9);
}

#[test]
fn covered_and_invisible_goals_give_zero() {
    // an opponent right in front of the target
    let t = DVec2::new(4.0, 0.0);
    assert_eq!(
        p_goal(t, &goal(), &[DVec2::new(4.15, 0.0)], BLOCK_RADIUS, 0.2),
        0.0
    );
    // target inside an opponent
    assert_eq!(p_goal(t, &goal(), &[t], BLOCK_RADIUS, 0.2), 0.0);
    // on or behind the goal line
    assert_eq!(
        p_goal(DVec2::new(6.0, 0.0), &goal(), &[], BLOCK_RADIUS, 0.2),
        0.0
    );
    assert_eq!(
        p_goal(DVec2::new(6.1, 0.0), &goal(), &[], BLOCK_RADIUS, 0.2),
        0.0
    );
}

#[test]
fn keeper_on_the_goal_line_blocks_its_chord() {
    // keeper centered on the goal line in the middle, target straight in front, close
    let t = DVec2::new(5.0, 0.0);
    let k = DVec2::new(6.0, 0.0);
    let got = free_goal_angle(t, &goal(), &[k], BLOCK_RADIUS);
    let want = brute_free_angle(t, &goal(), &[k], BLOCK_RADIUS, 20000);
    assert!((got - want).abs() < 1e-3, "got {got} want {want}");
    // the tangent point lies in front of the line: free from the tangent ray to the post
    let side = 0.9f64.atan() - BLOCK_RADIUS.asin();
    assert!((got - side).abs() < 1e-9, "got {got} want {side}");
    // keeper 5 cm behind the line: its tangent points lie behind it, the chord of half
    // length sqrt(r^2 - 0.05^2) on the line bounds the shadow
    let k = DVec2::new(6.05, 0.0);
    let got = free_goal_angle(t, &goal(), &[k], BLOCK_RADIUS);
    let h = (BLOCK_RADIUS * BLOCK_RADIUS - 0.05 * 0.05).sqrt();
    let side = 0.9f64.atan() - h.atan();
    assert!((got - side).abs() < 1e-9, "got {got} want {side}");
    let want = brute_free_angle(t, &goal(), &[k], BLOCK_RADIUS, 20000);
    assert!((got - want).abs() < 1e-3, "got {got} want {want}");
}

fn blocker() -> impl Strategy<Value = DVec2> {
    prop_oneof![
        (2.0..6.2f64, -1.5..1.5f64).prop_map(|(x, y)| DVec2::new(x, y)),
        (5.8..6.2f64, -1.0..1.0f64).prop_map(|(x, y)| DVec2::new(x, y)),
        (-6.0..6.0f64, -4.5..4.5f64).prop_map(|(x, y)| DVec2::new(x, y)),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn free_angle_matches_brute_force_rays(tx in -5.5..5.8f64, ty in -4.0..4.0f64,
                                           blockers in prop::collection::vec(blocker(), 0..8)) {
        let t = DVec2::new(tx, ty);
        prop_assume!(blockers.iter().all(|&c| (c - t).length() > BLOCK_RADIUS + 1e-3));
        let n = 8000;
        let got = free_goal_angle(t, &goal(), &blockers, BLOCK_RADIUS);
        let want = brute_free_angle(t, &goal(), &blockers, BLOCK_RADIUS, n);
        // two samples of angular resolution at most
        let step = 1.8 / n as f64 / (6.0 - tx);
        prop_assert!((got - want).abs() <= 2.5 * step + 1e-9, "got {got} want {want} step {step}");
        let pg = p_goal(t, &goal(), &blockers, BLOCK_RADIUS, 0.2);
        prop_assert!((pg - (want / 0.2).min(1.0)).abs() <= 2.5 * step / 0.2 + 1e-9);
    }

    #[test]
    fn adding_an_opponent_never_widens_the_gap(tx in -5.5..5.8f64, ty in -4.0..4.0f64,
                                               blockers in prop::collection::vec(blocker(), 0..6),
                                               extra in blocker()) {
        let t = DVec2::new(tx, ty);
        let before = free_goal_angle(t, &goal(), &blockers, BLOCK_RADIUS);
        let mut more = blockers.clone();
        more.push(extra);
        let after = free_goal_angle(t, &goal(), &more, BLOCK_RADIUS);
        prop_assert!(after <= before + 1e-12);
    }
}

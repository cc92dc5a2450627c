//! The kept grid and the remembered search give exactly what a fresh build and search
//! give, after standing obstacles move, appear or leave.

use super::GlobalPlanner;
use crate::obstacle::{FieldBorderObstacle, OpponentObstacle};
use crate::{ObstacleSet, PlanRequest};
use glam::DVec2;
use proptest::prelude::*;
use sslplan_trajectory::Limits;
use sslplan_world::Field;

/// The obstacle set of standing opponents at `opponents` (m) inside the field border, and
/// one moving opponent (not in the grid).
fn set_of(opponents: &[DVec2]) -> ObstacleSet {
    let mut set = ObstacleSet::with_capacity(opponents.len() + 2);
    set.push(FieldBorderObstacle::new(
        Field::DIVISION_A.playing_area(),
        0.1,
    ));
    for p in opponents {
        set.push(OpponentObstacle::new(*p, DVec2::ZERO));
    }
    set.push(OpponentObstacle::new(
        DVec2::new(0.0, -3.5),
        DVec2::new(1.0, 0.0),
    ));
    set
}

/// What one call of the global path gives: reached, length, waypoints, hold, the cells.
type Outcome = (bool, f64, Vec<DVec2>, Option<DVec2>, Vec<f32>);

fn call(g: &mut GlobalPlanner, set: &ObstacleSet, start: DVec2, dest: DVec2) -> Outcome {
    let limits = Limits::new(3.0, 3.0).unwrap();
    let req = PlanRequest::new(0, start, DVec2::ZERO, dest, limits);
    g.begin_call(u32::MAX);
    g.build_grid(&req, set, start, dest);
    let r = g.search(start, dest);
    (
        r.reaches,
        r.length,
        g.waypoints.clone(),
        g.hold,
        g.grid.clearance.clone(),
    )
}

/// The call on `g` and the same call on a planner with the same hold point but no kept
/// grid nor remembered search.
fn both(g: &mut GlobalPlanner, set: &ObstacleSet, start: DVec2, dest: DVec2) -> (Outcome, Outcome) {
    let mut fresh = GlobalPlanner {
        hold: g.hold,
        ..GlobalPlanner::default()
    };
    (
        call(g, set, start, dest),
        call(&mut fresh, set, start, dest),
    )
}

/// A wall at x = 0 from y = -4.5 up to `top` (m), robots 0.18 m apart.
fn wall(top: f64) -> Vec<DVec2> {
    (0..)
        .map(|k| DVec2::new(0.0, -4.5 + 0.18 * k as f64))
        .take_while(|p| p.y <= top)
        .collect()
}

#[test]
fn a_moved_wall_changes_the_route_as_a_fresh_build_does() {
    let (start, dest) = (DVec2::new(-2.0, -2.0), DVec2::new(2.0, -2.0));
    let mut g = GlobalPlanner::default();
    g.reserve();
    let low = set_of(&wall(2.5));
    let (first, fresh) = both(&mut g, &low, start, dest);
    assert_eq!(first, fresh);
    // The same obstacles again: the cells are kept (no new build).
    let generation = g.grid.generation;
    let (again, fresh) = both(&mut g, &low, start + DVec2::splat(0.01), dest);
    assert_eq!(g.grid.generation, generation, "kept");
    assert_eq!(again, fresh);
    // The wall grows up to the border: the way over its top is gone.
    let high = set_of(&wall(4.5));
    let (closed, fresh) = both(&mut g, &high, start, dest);
    assert_ne!(g.grid.generation, generation, "rebuilt");
    assert_eq!(closed, fresh);
    assert!(first.0 && !closed.0, "open, then closed");
    // One robot of the wall moves 5 cm: the cells change like a fresh build's.
    let mut moved = wall(2.5);
    moved[3].x += 0.05;
    let moved = set_of(&moved);
    let (after, fresh) = both(&mut g, &moved, start, dest);
    assert_eq!(after, fresh);
    assert_ne!(after.4, first.4);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    /// Over random standing obstacles, each frame moves, adds or removes one (or keeps
    /// them) and the robot moves a little: the kept grid and remembered search give the
    /// fresh build's outcome bit for bit.
    #[test]
    fn kept_grid_and_search_equal_fresh_ones(
        initial in prop::collection::vec((-5.5..5.5f64, -4.0..4.0f64), 1..40),
        frames in prop::collection::vec((0..4u8, 0..64usize, -0.3..0.3f64, -0.3..0.3f64), 1..12),
        sx in -5.0..5.0f64, sy in -4.0..4.0f64, dx in -5.0..5.0f64, dy in -4.0..4.0f64,
    ) {
        let mut opponents: Vec<DVec2> = initial.iter().map(|&(x, y)| DVec2::new(x, y)).collect();
        let (mut start, dest) = (DVec2::new(sx, sy), DVec2::new(dx, dy));
        let mut g = GlobalPlanner::default();
        g.reserve();
        for (op, k, ex, ey) in frames {
            let k = k % opponents.len().max(1);
            match op {
                0 if !opponents.is_empty() => opponents[k] += DVec2::new(ex, ey),
                1 => opponents.push(DVec2::new(ex * 18.0, ey * 13.0)),
                2 if opponents.len() > 1 => { opponents.remove(k); }
                _ => {}
            }
            let set = set_of(&opponents);
            let (kept, fresh) = both(&mut g, &set, start, dest);
            prop_assert_eq!(kept, fresh);
            start += DVec2::new(ey, ex) * 0.1;
        }
    }

    /// The same with the robot starting next to an opponent (where the endpoint rule opens
    /// blocked cells) and creeping a few millimetres per frame, mostly within one cell.
    #[test]
    fn kept_search_equals_fresh_one_next_to_an_obstacle(
        others in prop::collection::vec((-5.5..5.5f64, -4.0..4.0f64), 0..20),
        ox in -4.0..4.0f64, oy in -3.0..3.0f64, angle in 0.0..std::f64::consts::TAU,
        gap in 0.0..0.1f64,
        steps in prop::collection::vec((-0.02..0.02f64, -0.02..0.02f64), 1..16),
        dx in -5.0..5.0f64, dy in -4.0..4.0f64,
    ) {
        let o = DVec2::new(ox, oy);
        let mut opponents = vec![o];
        opponents.extend(others.iter().map(|&(x, y)| DVec2::new(x, y)));
        let set = set_of(&opponents);
        let r = OpponentObstacle::DEFAULT_RADIUS + gap;
        let mut start = o + r * DVec2::new(angle.cos(), angle.sin());
        let dest = DVec2::new(dx, dy);
        let mut g = GlobalPlanner::default();
        g.reserve();
        for (ex, ey) in steps {
            let (kept, fresh) = both(&mut g, &set, start, dest);
            prop_assert_eq!(kept, fresh);
            start += DVec2::new(ex, ey);
        }
    }
}

/// A closed ring of standing opponents around `center` (m), 0.18 m apart on radius `r`.
fn ring(center: DVec2, r: f64) -> Vec<DVec2> {
    let n = (std::f64::consts::TAU * r / 0.18).ceil() as usize;
    (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            center + r * DVec2::new(a.cos(), a.sin())
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]
    /// No way at all (the destination inside a closed ring): the robot moves about outside
    /// it, from frame to frame, sometimes next to an obstacle (opened cells), sometimes
    /// behind a second ring; the remembered component gives the fresh search's end and
    /// waypoints bit for bit.
    #[test]
    fn a_remembered_component_equals_a_fresh_search(
        cx in -3.5..3.5f64, cy in -2.0..2.0f64, r in 0.4..1.0f64,
        others in prop::collection::vec((-5.5..5.5f64, -4.0..4.0f64), 0..12),
        sx in -5.0..5.0f64, sy in -4.0..4.0f64,
        steps in prop::collection::vec((-0.3..0.3f64, -0.3..0.3f64), 2..14),
        ddx in -0.2..0.2f64, ddy in -0.2..0.2f64,
    ) {
        let c = DVec2::new(cx, cy);
        let mut opponents = ring(c, r);
        opponents.extend(others.iter().map(|&(x, y)| DVec2::new(x, y)));
        let set = set_of(&opponents);
        let dest = c + DVec2::new(ddx, ddy);
        let mut start = DVec2::new(sx, sy);
        let mut g = GlobalPlanner::default();
        g.reserve();
        for (ex, ey) in steps {
            g.hold = None;
            let (kept, fresh) = both(&mut g, &set, start, dest);
            prop_assert_eq!(kept, fresh);
            start = (start + DVec2::new(ex, ey)).clamp(DVec2::new(-5.9, -4.4), DVec2::new(5.9, 4.4));
        }
    }
}

#[test]
fn a_start_in_the_remembered_component_searches_only_to_its_end() {
    let c = DVec2::new(3.0, 1.0);
    let set = set_of(&ring(c, 0.6));
    let mut g = GlobalPlanner::default();
    g.reserve();
    let first = call(&mut g, &set, DVec2::new(-4.0, -3.0), c);
    assert!(!first.0, "no way");
    let memo = g.astar.component_memo;
    assert!(memo.is_some(), "component remembered");
    // Further on the same component: the same end (the hold point), and the memo kept.
    for k in 1..6 {
        let start = DVec2::new(-4.0 + 0.7 * k as f64, -3.0 + 0.4 * k as f64);
        let (kept, fresh) = both(&mut g, &set, start, c);
        assert_eq!(kept, fresh);
        assert_eq!(
            kept.2.last(),
            first.2.last(),
            "same nearest reachable point"
        );
        assert_eq!(g.astar.component_memo, memo);
        assert_eq!(
            g.astar.component_reuses, k,
            "only the search to the end ran"
        );
    }
}

/// One call with at most `cap` grid cells: its outcome, whether it is pending, the cells.
fn call_capped(
    g: &mut GlobalPlanner,
    set: &ObstacleSet,
    start: DVec2,
    dest: DVec2,
    cap: u32,
) -> (Outcome, bool, u32) {
    let limits = Limits::new(3.0, 3.0).unwrap();
    let req = PlanRequest::new(0, start, DVec2::ZERO, dest, limits);
    g.begin_call(cap);
    g.build_grid(&req, set, start, dest);
    let r = g.search(start, dest);
    let out = (
        r.reaches,
        r.length,
        g.waypoints.clone(),
        g.hold,
        g.grid.clearance.clone(),
    );
    (out, r.pending, g.cells_expanded)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(40))]
    /// A search spread over calls by a small cap of cells: no call closes more than the
    /// cap, the calls close together exactly what one uncapped search closes, and the route
    /// is the uncapped one bit for bit (with or without a way: sometimes a ring closes the
    /// destination in).
    #[test]
    fn a_search_spread_over_calls_equals_one_search(
        opponents in prop::collection::vec((-5.5..5.5f64, -4.0..4.0f64), 0..40),
        closed_in in any::<bool>(),
        cap in 1..3000u32,
        sx in -5.0..5.0f64, sy in -4.0..4.0f64, dx in -3.0..3.0f64, dy in -2.0..2.0f64,
    ) {
        let mut opponents: Vec<DVec2> = opponents.iter().map(|&(x, y)| DVec2::new(x, y)).collect();
        let (start, dest) = (DVec2::new(sx, sy), DVec2::new(dx, dy));
        if closed_in {
            opponents.extend(ring(dest, 0.7));
        }
        let set = set_of(&opponents);
        let mut one = GlobalPlanner::default();
        let (expected, pending, total) = call_capped(&mut one, &set, start, dest, u32::MAX);
        prop_assert!(!pending);
        let mut spread = GlobalPlanner::default();
        let mut closed = 0u64;
        let mut calls = 0u64;
        loop {
            let (out, pending, cells) = call_capped(&mut spread, &set, start, dest, cap);
            prop_assert!(cells <= cap);
            closed += cells as u64;
            calls += 1;
            if !pending {
                prop_assert_eq!(out, expected.clone());
                break;
            }
            prop_assert_eq!(cells, cap, "a pending call used all its cells");
            prop_assert!(calls <= total as u64 / cap as u64 + 1);
        }
        prop_assert_eq!(closed, total as u64);
    }
}

//! No heap allocation per planning call in steady state, proven with a counting allocator.

use sslplan_planner::team::build_obstacles;
use sslplan_planner::TeamModel;
use sslplan_planner::{ObstacleSet, PlanRequest, Planner};
use sslplan_trajectory::Limits;
use sslplan_world::constellation::{random, wall};
use sslplan_world::DVec2;

#[global_allocator]
static GLOBAL: sslplan_alloc_count::Counting = sslplan_alloc_count::Counting;

/// Drives robot 0 through `frames` frames of `c`, rebuilding the obstacle set every frame
/// as a caller would; returns the allocations counted while `count` is set.
fn drive(
    planner: &mut Planner,
    set: &mut ObstacleSet,
    c: &sslplan_world::constellation::Constellation,
    state: &mut (DVec2, DVec2, f64),
    frames: usize,
    count: bool,
) -> usize {
    let limits = Limits::new(3.0, 3.0).unwrap();
    let (model, world) = (TeamModel::default(), c.snapshot());
    if count {
        sslplan_alloc_count::start_this_thread();
    }
    for _ in 0..frames {
        build_obstacles(&model, sslplan_world::Team::Blue, &world, &[], set);
        let (pos, vel, t) = *state;
        let req = PlanRequest::new(0, pos, vel, c.dest, limits).at_time(t);
        let r = planner.plan(&req, set).expect("plan");
        let s = r.trajectory.state(0.01);
        *state = (s.pos, s.vel, t + 0.01);
    }
    let counted = sslplan_alloc_count::stop();
    if count {
        counted
    } else {
        0
    }
}

#[test]
fn planning_allocates_nothing_in_steady_state() {
    let mut set = ObstacleSet::with_capacity(64);
    let mut planner = Planner::default();
    for c in [random(11), random(12), wall()] {
        planner.reset();
        let mut state = (c.start, DVec2::ZERO, 0.0);
        // Warm up: buffers grow to their working size.
        drive(&mut planner, &mut set, &c, &mut state, 30, false);
        let n = drive(&mut planner, &mut set, &c, &mut state, 300, true);
        assert_eq!(n, 0, "allocations in 300 frames of a constellation");
    }
    // The counter works: a Vec allocates.
    sslplan_alloc_count::start_this_thread();
    let v: Vec<u64> = Vec::with_capacity(8);
    assert!(sslplan_alloc_count::stop() >= 1);
    drop(v);
}

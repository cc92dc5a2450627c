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

/// Robot 0 of `c` walled in by standing opponents: the wall of figure 5 and a destination
/// boxed in by a 0.3 m lattice (no way at all).
fn global_cases() -> Vec<(ObstacleSet, DVec2, DVec2)> {
    let model = TeamModel::default();
    let mut out = Vec::new();
    let c = wall();
    let mut set = ObstacleSet::with_capacity(64);
    build_obstacles(
        &model,
        sslplan_world::Team::Blue,
        &c.snapshot(),
        &[],
        &mut set,
    );
    out.push((set, c.start, c.dest));
    let mut world = sslplan_world::WorldSnapshot::new(0.0, sslplan_world::Field::DIVISION_A);
    world.robots.push(sslplan_world::RobotSnapshot::at_rest(
        sslplan_world::Team::Blue,
        0,
        DVec2::new(2.0, 0.0),
    ));
    for i in 0..7 {
        for j in 0..9 {
            let p = DVec2::new(5.85 - 0.3 * i as f64, 4.35 - 0.3 * j as f64);
            let id = (i * 9 + j) as u32;
            world.robots.push(sslplan_world::RobotSnapshot::at_rest(
                sslplan_world::Team::Yellow,
                id,
                p,
            ));
        }
    }
    let mut set = ObstacleSet::with_capacity(64);
    build_obstacles(&model, sslplan_world::Team::Blue, &world, &[], &mut set);
    out.push((set, DVec2::new(2.0, 0.0), DVec2::new(5.5, 4.0)));
    out
}

#[test]
fn the_global_path_allocates_nothing_in_steady_state() {
    let limits = Limits::new(3.0, 3.0).unwrap();
    for (case, (set, start, dest)) in global_cases().into_iter().enumerate() {
        let mut planner = Planner::default();
        // Warm up: whole passes grow the buffers (the sampled intermediate destinations
        // depend on the call count, so passes differ a little); the third is counted.
        for _ in 0..2 {
            global_pass(&mut planner, &set, start, dest, limits, false);
            planner.reset();
        }
        let (global_plans, n) = global_pass(&mut planner, &set, start, dest, limits, true);
        // The wall is passed on global candidates; before the lattice the robot holds on
        // the search's own candidates (the grid is still built and searched).
        assert!(
            case == 1 || global_plans > 100,
            "the global path ran: {global_plans} plans"
        );
        assert_eq!(
            n, 0,
            "case {case}: allocations in 330 frames following the global path"
        );
    }
}

/// Drives robot 0 for 330 frames; returns the global plans among them and the allocations
/// counted (when `count`).
fn global_pass(
    planner: &mut Planner,
    set: &ObstacleSet,
    start: DVec2,
    dest: DVec2,
    limits: Limits,
    count: bool,
) -> (usize, usize) {
    {
        let (mut pos, mut vel, mut t) = (start, DVec2::ZERO, 0.0);
        let mut global_plans = 0;
        if count {
            sslplan_alloc_count::start_this_thread();
        }
        for _ in 0..330 {
            let req = PlanRequest::new(0, pos, vel, dest, limits).at_time(t);
            let r = planner.plan(&req, set).expect("plan");
            if r.kind == sslplan_planner::CandidateKind::Global {
                global_plans += 1;
            }
            let s = r.trajectory.state(0.01);
            (pos, vel, t) = (s.pos, s.vel, t + 0.01);
        }
        let n = sslplan_alloc_count::stop();
        (global_plans, if count { n } else { 0 })
    }
}

//! The per-call work cap (`PlannerParams::max_trajectories_per_call`): whatever the input,
//! one call generates and steps a bounded number of trajectories, says so when it stops
//! early, and still returns a finite plan. Checked on counts, never on time.

use sslplan_planner::{CandidateKind, ObstacleSet, PlanRequest, Planner, PlannerParams};
use sslplan_trajectory::Limits;
use sslplan_world::constellation::random;
use sslplan_world::DVec2;

fn lim() -> Limits {
    Limits::new(3.0, 3.0).unwrap()
}

fn crowded() -> (ObstacleSet, sslplan_world::constellation::Constellation) {
    let c = random(3);
    let mut set = ObstacleSet::new();
    constellation_obstacles(&c, &mut set);
    (set, c)
}

/// The most steps a call can take: every generated trajectory stepped at most once per
/// collision step, plus the shared start step.
fn step_bound(params: &PlannerParams, trajectories: u32) -> u64 {
    let steps = (params.collision_lookahead / params.collision_step + 1e-9).floor() as u64 + 1;
    trajectories as u64 * steps + 1
}

fn assert_finite(r: &sslplan_planner::PlanResult) {
    let t = &r.trajectory;
    assert!(t.total_time().is_finite());
    for k in 0..=50 {
        let s = t.state(t.total_time() * k as f64 / 50.0);
        assert!(s.pos.is_finite() && s.vel.is_finite());
    }
}

#[test]
fn absurd_inputs_hit_the_cap_and_stay_bounded() {
    let (set, c) = crowded();
    let params = PlannerParams::default();
    let cap = params.max_trajectories_per_call;
    let absurd = [
        // 1e6 m/s through the crowd: the first trajectories last for days.
        PlanRequest::new(0, c.start, DVec2::new(1e6, 0.0), c.dest, lim()),
        PlanRequest::new(0, c.start, DVec2::new(-7e5, 7e5), c.dest, lim()),
        // Huge positions and a huge velocity together.
        PlanRequest::new(
            0,
            DVec2::new(9e5, -9e5),
            DVec2::new(1e6, 1e6),
            c.dest,
            lim(),
        ),
    ];
    let n_obstacles = set.len() as u64;
    for req in absurd {
        let mut planner = Planner::new(params);
        for debug in [false, true] {
            let r = planner.plan(&req.with_debug(debug), &set).unwrap();
            let n = r.counters;
            assert!(n.trajectories_generated <= cap, "{n:?}");
            assert!(n.work_cap_hit, "{n:?}");
            assert!((n.steps as u64) <= step_bound(&params, n.trajectories_generated));
            assert!((n.collision_checks as u64) <= n.steps as u64 * n_obstacles);
            assert_finite(&r);
            // Debug records only what was rated.
            if debug {
                assert_eq!(planner.debug_candidates().len(), n.candidates as usize);
            }
        }
    }
}

#[test]
fn normal_planning_never_reaches_the_cap() {
    let (set, c) = crowded();
    let mut planner = Planner::default();
    let (mut pos, mut vel) = (c.start, DVec2::ZERO);
    let mut most = 0;
    for k in 0..200 {
        let req = PlanRequest::new(0, pos, vel, c.dest, lim()).at_time(k as f64 * 0.01);
        let r = planner.plan(&req, &set).unwrap();
        assert!(!r.counters.work_cap_hit);
        most = most.max(r.counters.trajectories_generated);
        let s = r.trajectory.state(0.01);
        pos = s.pos;
        vel = s.vel;
    }
    // The scene makes the planner search, far below the cap.
    assert!(most > 20, "{most}");
    assert!(most * 3 < PlannerParams::default().max_trajectories_per_call);
}

#[test]
fn a_small_cap_falls_back_to_the_best_candidate_rated_so_far() {
    let (set, c) = crowded();
    let req = PlanRequest::new(0, c.start, DVec2::ZERO, c.dest, lim());
    let uncapped = Planner::default().plan(&req, &set).unwrap();
    assert!(uncapped.counters.trajectories_generated > 12);
    for cap in [1, 2, 12] {
        let mut params = PlannerParams::default();
        params.max_trajectories_per_call = cap;
        let mut planner = Planner::new(params);
        let r = planner.plan(&req.with_debug(true), &set).unwrap();
        assert!(r.counters.trajectories_generated <= cap);
        assert!(r.counters.work_cap_hit);
        assert_finite(&r);
        // The chosen plan is the lowest penalty among the candidates rated.
        let best = planner
            .debug_candidates()
            .iter()
            .map(|d| d.penalty.total)
            .fold(f64::INFINITY, f64::min);
        assert_eq!(r.penalty.total, best);
        if cap < 3 {
            // Room for the direct trajectory only (a two-part one needs two more).
            assert_eq!(r.kind, CandidateKind::Direct);
        }
    }
    let mut params = PlannerParams::default();
    params.max_trajectories_per_call = 0;
    assert!(Planner::new(params).plan(&req, &set).is_err());
}

/// The obstacles robot 0 plans against in `c`: the team planner's builder on the
/// constellation's snapshot.
fn constellation_obstacles(c: &sslplan_world::constellation::Constellation, set: &mut ObstacleSet) {
    let model = sslplan_planner::TeamModel::default();
    let mut w = c.snapshot();
    w.robots.remove(0); // robot 0 plans; independent checks need no obstacle of its own
    sslplan_planner::team::build_obstacles(&model, sslplan_world::Team::Blue, &w, &[], set);
}

/// An adversarial trap for the global path's grid (`scenarios/trap_lattice.json`): the
/// destination inside a lattice of standing opponents 0.3 m apart in the corner of the
/// field. With no way, the search has to close the whole rest of the field to find the
/// reachable point nearest to the destination.
fn lattice() -> (ObstacleSet, DVec2) {
    let mut w = sslplan_world::WorldSnapshot::new(0.0, sslplan_world::Field::DIVISION_A);
    let mut id = 0;
    for ix in 0..9 {
        for iy in 0..10 {
            let p = DVec2::new(3.45 + 0.3 * ix as f64, 1.65 + 0.3 * iy as f64);
            w.robots.push(sslplan_world::RobotSnapshot::at_rest(
                sslplan_world::Team::Yellow,
                id,
                p,
            ));
            id += 1;
        }
    }
    let mut set = ObstacleSet::new();
    let model = sslplan_planner::TeamModel::default();
    sslplan_planner::team::build_obstacles(&model, sslplan_world::Team::Blue, &w, &[], &mut set);
    (set, DVec2::new(5.0, 3.0))
}

#[test]
fn an_adversarial_lattice_spreads_the_global_search_over_calls() {
    let (set, dest) = lattice();
    let cap = PlannerParams::default().max_grid_cells_per_call;
    let mut uncapped = PlannerParams::default();
    uncapped.max_grid_cells_per_call = u32::MAX;
    let mut one = Planner::new(uncapped);
    let mut capped = Planner::default();
    // The robot drives towards the lattice; until a search needs more than the cap, both
    // planners plan the same.
    let (mut pos, mut vel) = (DVec2::new(-2.0, -1.0), DVec2::ZERO);
    let (req, expected, first) = (0..1500)
        .find_map(|_| {
            let req = PlanRequest::new(0, pos, vel, dest, lim());
            let a = one.plan(&req, &set).unwrap();
            let b = capped.plan(&req, &set).unwrap();
            if a.counters.grid_cells_expanded > cap {
                return Some((req, a, b));
            }
            assert_eq!(a, b);
            let s = a.trajectory.state(0.01);
            (pos, vel) = (s.pos, s.vel);
            None
        })
        .expect("a search larger than the cap");
    let total = expected.counters.grid_cells_expanded;
    assert!(!expected.counters.grid_cap_hit);
    assert!(first.counters.grid_cap_hit);
    assert_eq!(first.counters.grid_cells_expanded, cap);
    assert_finite(&first);
    // The capped planner closed only the cap in that call, and going on from where it
    // stopped (the same request again) it closes together what the one search closed,
    // then holds.
    let mut closed = cap;
    for call in 1.. {
        let r = capped.plan(&req, &set).unwrap();
        let n = r.counters;
        assert!(n.grid_cells_expanded <= cap, "{n:?}");
        assert_finite(&r);
        closed += n.grid_cells_expanded;
        if !n.grid_cap_hit {
            assert_eq!(closed, total);
            // No way: it holds at a reachable point outside the lattice (the route itself
            // is the one search's, `global::tests`).
            assert_eq!(r.kind, CandidateKind::Global);
            assert!(r.dest.x < 3.45 - 0.18, "{:?}", r.dest);
            break;
        }
        assert_eq!(n.grid_cells_expanded, cap);
        assert!(call <= total / cap, "{call} calls");
    }
    // The next call keeps holding without a long search.
    let r = capped.plan(&req, &set).unwrap();
    assert!(!r.counters.grid_cap_hit);
    assert!(r.counters.grid_cells_expanded < cap);
    // A zero cap is refused.
    let mut zero = PlannerParams::default();
    zero.max_grid_cells_per_call = 0;
    assert!(Planner::new(zero).plan(&req, &set).is_err());
}

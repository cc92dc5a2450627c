//! `PlannerParams::global_follow_angles`: while the robot follows the global path on a
//! candidate that drives freely to its waypoint, the search rates fewer destinations, and
//! the robot still passes the wall of figure 5 through the top gap.

use sslplan_planner::team::build_obstacles;
use sslplan_planner::{CandidateKind, ObstacleSet, PlanRequest, Planner, PlannerParams, TeamModel};
use sslplan_trajectory::Limits;
use sslplan_world::constellation::wall;
use sslplan_world::DVec2;

/// Drives robot 0 of the wall for 1000 frames (10 s); returns the global plans, the
/// trajectories generated on them, and where the robot ends (m).
fn pass(params: PlannerParams) -> (usize, u64, DVec2) {
    let limits = Limits::new(3.0, 3.0).unwrap();
    let c = wall();
    let mut set = ObstacleSet::with_capacity(64);
    build_obstacles(
        &TeamModel::default(),
        sslplan_world::Team::Blue,
        &c.snapshot(),
        &[],
        &mut set,
    );
    let mut planner = Planner::new(params);
    let (mut pos, mut vel, mut t) = (c.start, DVec2::ZERO, 0.0);
    let (mut plans, mut trajectories) = (0, 0);
    for _ in 0..1000 {
        let req = PlanRequest::new(0, pos, vel, c.dest, limits).at_time(t);
        let r = planner.plan(&req, &set).expect("plan");
        if r.kind == CandidateKind::Global {
            plans += 1;
            trajectories += u64::from(r.counters.trajectories_generated);
        }
        let s = r.trajectory.state(0.01);
        (pos, vel, t) = (s.pos, s.vel, t + 0.01);
    }
    (plans, trajectories, pos)
}

#[test]
fn following_the_global_path_rates_fewer_destinations_and_still_passes_the_wall() {
    let mut every = PlannerParams::default();
    every.global_follow_angles = 0;
    let all = pass(every);
    let few = pass(PlannerParams::default());
    let dest = wall().dest;
    for (name, (plans, _, end)) in [("all angles", all), ("few angles", few)] {
        assert!(plans > 100, "{name}: the global path ran ({plans} plans)");
        assert!(end.distance(dest) < 0.05, "{name}: reached, ends at {end}");
    }
    let (per_all, per_few) = (all.1 as f64 / all.0 as f64, few.1 as f64 / few.0 as f64);
    assert!(
        per_few < 0.8 * per_all,
        "trajectories per global plan: {per_few:.1} with few angles, {per_all:.1} with all"
    );
}

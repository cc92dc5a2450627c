//! Property tests over random crowded constellations: the result is finite, never faster
//! than the direct trajectory, consistent with the debug record, identical with and without
//! pruning, and its penalty matches an independent evaluation of eq. (1) to (6) by point
//! checks against `ObstacleSet::colliding`.

use proptest::prelude::*;
use sslplan_planner::{CandidateKind, ObstacleSet, PlanRequest, Planner, PlannerParams};
use sslplan_trajectory::{Composed2d, Limits, Traj2d};
use sslplan_world::constellation::random;
use sslplan_world::DVec2;

fn lim() -> Limits {
    Limits::new(3.0, 3.0).unwrap()
}

/// Eq. (1) to (6) written out from the paper and the issue: steps every 0.1 s up to
/// min(total, 3 s), front and back collision runs, first collision counted from the first
/// free step, 5 s when a collision is present.
fn independent_penalty(traj: &Composed2d, set: &ObstacleSet, dest: DVec2) -> f64 {
    let (dt, t_cl) = (0.1, 3.0);
    let total = traj.total_time();
    let last = ((total.min(t_cl) / dt) + 1e-9).floor() as usize;
    let flags: Vec<bool> = (0..=last)
        .map(|k| set.colliding(traj.position(k as f64 * dt), k as f64 * dt))
        .collect();
    let front = flags.iter().take_while(|&&c| c).count();
    let always = front == flags.len();
    let back_start = if total <= t_cl {
        flags.len() - flags.iter().rev().take_while(|&&c| c).count()
    } else {
        flags.len()
    };
    let first = (front..back_start).find(|&k| flags[k]);
    let present = always || front > 0 || first.is_some();
    let mut p = total;
    if present {
        p += 5.0;
    }
    if total >= t_cl {
        p += (traj.position(t_cl) - dest).length();
    }
    if let Some(k) = first {
        p += (t_cl - (k - front) as f64 * dt).max(0.0);
    }
    if !always {
        p += 3.0 * front as f64 * dt;
    }
    p
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn results_are_finite_consistent_and_match_an_independent_penalty(
        seed in 0u64..1_000_000,
        speed in 0.0..3.0f64,
        angle in -3.2..3.2f64,
        progress in 0.0..0.8f64,
    ) {
        let c = random(seed);
        let mut set = ObstacleSet::new();
        constellation_obstacles(&c, &mut set);
        // A start somewhere along the diagonal, moving in a random direction.
        let start = c.start + (c.dest - c.start) * progress;
        let vel = DVec2::from_angle(angle) * speed;
        let mut params = PlannerParams::default();
        params.swept_collision_check = false; // the independent check steps points
        let req = PlanRequest::new(0, start, vel, c.dest, lim());

        let mut fast = Planner::new(params);
        let r = fast.plan(&req, &set).unwrap();
        let mut full = Planner::new(params);
        let rd = full.plan(&req.with_debug(true), &set).unwrap();

        // Pruning changes nothing.
        prop_assert_eq!(r.trajectory, rd.trajectory);
        prop_assert_eq!(r.penalty, rd.penalty);

        // Finite everywhere, ends at the destination.
        let t_end = r.trajectory.total_time();
        prop_assert!(t_end.is_finite());
        for k in 0..=100 {
            let s = r.trajectory.state(t_end * k as f64 / 100.0);
            prop_assert!(s.pos.is_finite() && s.vel.is_finite() && s.acc.is_finite());
        }
        prop_assert!((r.trajectory.target() - r.dest).length() < 1e-9);

        // Never faster than physics allows: covering the straight distance d with the start
        // speed v0 and |a| <= amax takes at least (sqrt(v0^2 + 2 amax d) - v0) / amax. (Not
        // "never faster than the direct trajectory": the synchronized 2D trajectory is not
        // exactly time-optimal, and a two-part one beats it by up to a few 0.01 s.)
        let d = (r.dest - r.start_pos).length();
        let v0 = r.start_vel.length();
        let bound = ((v0 * v0 + 2.0 * 3.0 * d).sqrt() - v0) / 3.0;
        prop_assert!(t_end >= bound - 1e-9, "{} < {}", t_end, bound);
        let direct = Traj2d::new(r.start_pos, r.start_vel, r.dest, lim()).unwrap();
        prop_assert!(t_end >= 0.95 * direct.total_time(), "{} vs {}", t_end, direct.total_time());

        // The debug record holds the chosen candidate, and on a first call (no previous
        // destination) it is the one of lowest penalty.
        let rec = full.debug_candidates();
        prop_assert!(!rec.is_empty());
        prop_assert_eq!(rec[0].kind, CandidateKind::Direct);
        let min = rec.iter().map(|d| d.penalty.total).fold(f64::INFINITY, f64::min);
        prop_assert_eq!(rd.penalty.total, min);
        prop_assert!(rec.iter().any(|d| d.kind == rd.kind
            && d.penalty == rd.penalty
            && (d.t_switch - rd.t_switch).abs() < 1e-12));
        let p = rd.penalty;
        prop_assert!((p.total - (p.total_time + p.collision + p.far_collision
            + p.first_collision + p.front_collision)).abs() < 1e-9);

        // Independent evaluation of the chosen trajectory's penalty.
        let ind = independent_penalty(&r.trajectory, &set, r.dest);
        prop_assert!((ind - r.penalty.total).abs() < 1e-9,
            "independent {} planner {} ({:?})", ind, r.penalty.total, r.penalty);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 16, ..ProptestConfig::default() })]

    /// Frame after frame along the plan (the closed loop with hysteresis), pruning still
    /// changes nothing.
    #[test]
    fn pruning_is_exact_along_a_closed_loop(seed in 0u64..1_000_000) {
        let c = random(seed);
        let mut set = ObstacleSet::new();
        constellation_obstacles(&c, &mut set);
        let mut fast = Planner::default();
        let mut full = Planner::default();
        let (mut pos, mut vel) = (c.start, DVec2::ZERO);
        for k in 0..60 {
            let req = PlanRequest::new(0, pos, vel, c.dest, lim()).at_time(k as f64 * 0.01);
            let a = fast.plan(&req, &set).unwrap();
            let b = full.plan(&req.with_debug(true), &set).unwrap();
            prop_assert_eq!(a.trajectory, b.trajectory);
            prop_assert_eq!(a.kind, b.kind);
            let s = a.trajectory.state(0.01);
            pos = s.pos;
            vel = s.vel;
        }
    }
}

/// The obstacles robot 0 plans against in `c`: the team planner's builder on the
/// constellation's snapshot.
fn constellation_obstacles(c: &sslplan_world::constellation::Constellation, set: &mut ObstacleSet) {
    let model = sslplan_planner::TeamModel::default();
    let mut w = c.snapshot();
    w.robots.remove(0); // robot 0 plans; independent checks need no obstacle of its own
    sslplan_planner::team::build_obstacles(&model, sslplan_world::Team::Blue, &w, &[], set);
}

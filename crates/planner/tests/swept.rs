//! The default swept collision check against an independent computation: the true motion
//! of the robot (the returned trajectory) and of every obstacle (its own `distance`),
//! sampled densely in time between two collision steps.
//!
//! The swept check treats the motion within a step as linear. A trajectory with
//! acceleration at most `amax` lies within `amax dt^2 / 8` of that chord, so a step whose
//! true motion enters an obstacle deeper than that bound must be flagged, and a step whose
//! true motion stays farther away than it must not be. Steps in between may go either way;
//! the planner's result must match one of those choices.

use proptest::prelude::*;
use sslplan_planner::{
    CircleObstacle, CollisionInfo, DefenseAreaObstacle, FieldBorderObstacle, ObstacleSet,
    OpponentObstacle, PlanRequest, Planner, PlannerParams, RectObstacle,
};
use sslplan_trajectory::{Composed2d, Limits};
use sslplan_world::{DVec2, Rect};

const AMAX: f64 = 3.0;
/// Samples of the true motion per collision step.
const SAMPLES: usize = 200;

#[derive(Debug, Clone, Copy, PartialEq)]
enum Step {
    Hit,
    Miss,
    Unsure,
}

/// Smallest signed distance between the trajectory and any obstacle over `[t0, t1]`.
fn closest(traj: &Composed2d, set: &ObstacleSet, t0: f64, t1: f64, samples: usize) -> f64 {
    let mut d = f64::INFINITY;
    for i in 0..=samples {
        let t = t0 + (t1 - t0) * i as f64 / samples.max(1) as f64;
        let p = traj.position(t);
        for o in set.iter() {
            d = d.min(o.distance(p, t));
        }
    }
    d
}

/// What each collision step must give, from the true motion: the start as a point, every
/// later step as the motion since the step before.
fn step_verdicts(traj: &Composed2d, set: &ObstacleSet, p: &PlannerParams) -> Vec<Step> {
    let dt = p.collision_step;
    let t_end = traj.total_time().min(p.collision_lookahead);
    let last = (t_end / dt + 1e-9).floor() as usize;
    // Chord deviation plus what sampling at SAMPLES per step can miss (relative speed below
    // 5 m/s, distances are 1-Lipschitz).
    let slack = AMAX * dt * dt / 8.0 + 5.0 * dt / SAMPLES as f64 / 2.0 + 1e-6;
    (0..=last)
        .map(|k| {
            let (d, eps) = if k == 0 {
                (closest(traj, set, 0.0, 0.0, 0), 1e-9)
            } else {
                let t = k as f64 * dt;
                (closest(traj, set, t - dt, t, SAMPLES), slack)
            };
            if d < -eps {
                Step::Hit
            } else if d > eps {
                Step::Miss
            } else {
                Step::Unsure
            }
        })
        .collect()
}

/// The collision runs the crate documents (front, back, first intermediate collision) from
/// per-step flags, written out here: (front duration, always colliding, first collision
/// time, back duration).
fn runs(flags: &[bool], total: f64, p: &PlannerParams) -> (f64, bool, Option<f64>, f64) {
    let dt = p.collision_step;
    let last = flags.len() - 1;
    let back_start = if total <= p.collision_lookahead {
        flags.len() - flags.iter().rev().take_while(|&&c| c).count()
    } else {
        flags.len()
    };
    let first_free = flags[..back_start].iter().take_while(|&&c| c).count();
    let always = first_free >= back_start;
    let first = (first_free + 1..back_start).find(|&k| flags[k]);
    let front = if always { 0.0 } else { first_free as f64 * dt };
    let back = if back_start <= last && !always {
        (last + 1 - back_start) as f64 * dt
    } else {
        0.0
    };
    (front, always, first.map(|k| k as f64 * dt), back)
}

/// Whether the planner's stepping of `traj` agrees with some choice for the unsure steps.
fn agrees(info: &CollisionInfo, traj: &Composed2d, verdicts: &[Step], p: &PlannerParams) -> bool {
    let unsure: Vec<usize> = (0..verdicts.len())
        .filter(|&k| verdicts[k] == Step::Unsure)
        .collect();
    let got = (
        info.front_collision_duration,
        info.always_colliding,
        info.first_collision_time,
        info.back_collision_duration,
    );
    (0u32..1 << unsure.len()).any(|choice| {
        let mut flags: Vec<bool> = verdicts.iter().map(|&v| v == Step::Hit).collect();
        for (bit, &k) in unsure.iter().enumerate() {
            flags[k] = choice >> bit & 1 == 1;
        }
        let want = runs(&flags, traj.total_time(), p);
        (want.0 - got.0).abs() < 1e-9
            && want.1 == got.1
            && match (want.2, got.2) {
                (Some(a), Some(b)) => (a - b).abs() < 1e-9,
                (None, None) => true,
                _ => false,
            }
            && (want.3 - got.3).abs() < 1e-9
    })
}

/// Plans once with the debug record and returns the direct trajectory's stepping.
fn direct_stepping(req: &PlanRequest, set: &ObstacleSet) -> (Composed2d, CollisionInfo) {
    let mut planner = Planner::default();
    planner.plan(&req.with_debug(true), set).unwrap();
    let direct = planner.debug_candidates()[0];
    assert_eq!(direct.kind, sslplan_planner::CandidateKind::Direct);
    let traj = Composed2d::single(
        sslplan_trajectory::Traj2d::new(
            req.pos,
            req.vel,
            direct.intermediate_destination,
            req.limits,
        )
        .unwrap(),
    );
    (traj, direct.collision)
}

fn rect_around(c: DVec2, w: f64, h: f64) -> Rect {
    Rect::from_corners(c - DVec2::new(w, h) * 0.5, c + DVec2::new(w, h) * 0.5)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn swept_check_matches_the_densely_sampled_true_motion(
        start in (-2.0..2.0f64, -2.0..2.0f64),
        speed in 0.0..3.0f64,
        angle in -3.2..3.2f64,
        dest in (-3.0..3.0f64, -2.5..2.5f64),
        along in proptest::collection::vec(0.0..1.0f64, 5),
        offsets in proptest::collection::vec((-0.5..0.5f64, -0.5..0.5f64), 5),
        opp_vel in proptest::collection::vec((-2.0..2.0f64, -2.0..2.0f64), 2),
        sizes in proptest::collection::vec(0.02..0.6f64, 4),
    ) {
        let start = DVec2::new(start.0, start.1);
        let dest = DVec2::new(dest.0, dest.1);
        let near_path = |i: usize| start.lerp(dest, along[i]) + DVec2::new(offsets[i].0, offsets[i].1);
        let mut set = ObstacleSet::new();
        set.push(FieldBorderObstacle::new(rect_around(DVec2::ZERO, 8.0, 6.0), 0.0));
        for (i, v) in opp_vel.iter().enumerate() {
            // A circle at constant velocity over the whole lookahead.
            let mut o = OpponentObstacle::new(near_path(i), DVec2::new(v.0, v.1));
            o.acc = 0.0;
            o.horizon = 10.0;
            set.push(o);
        }
        set.push(CircleObstacle::new(near_path(2), sizes[0]));
        set.push(RectObstacle::new(rect_around(near_path(3), sizes[1], sizes[2])));
        set.push(DefenseAreaObstacle::with_margin(rect_around(near_path(4), sizes[2], sizes[1]), sizes[3] * 0.5));
        let vel = DVec2::from_angle(angle) * speed;
        let req = PlanRequest::new(0, start, vel, dest, Limits::new(3.0, AMAX).unwrap());
        let (traj, info) = direct_stepping(&req, &set);
        let params = PlannerParams::default();
        let verdicts = step_verdicts(&traj, &set, &params);
        let unsure = verdicts.iter().filter(|&&v| v == Step::Unsure).count();
        prop_assume!(unsure <= 10);
        prop_assert!(agrees(&info, &traj, &verdicts, &params),
            "planner {:?}\nsteps {:?}", info, verdicts);
    }
}

/// A thin wall between two collision steps, off their midpoint: at 3 m/s the steps lie
/// 0.3 m apart, and neither the steps nor the midpoint of their segment touch the wall.
/// The swept check must still see it (a midpoint test would not), for a rectangle and for
/// a defense area's rounded corner.
#[test]
fn a_thin_wall_between_two_steps_is_seen() {
    let params = PlannerParams::default();
    let start = DVec2::new(-1.0, 0.0);
    let vel = DVec2::new(3.0, 0.0);
    let dest = DVec2::new(4.0, 0.0);
    let req = PlanRequest::new(0, start, vel, dest, Limits::new(3.0, AMAX).unwrap());
    // Cruising at vmax: the steps are at x = -1.0, -0.7, -0.4, ...; the midpoints at -0.85, ...
    let wall = Rect::from_corners(DVec2::new(-0.62, -1.0), DVec2::new(-0.60, 1.0));
    // A narrow defense area whose margin (rounded corners) the path enters between steps 3
    // (x = -0.1) and 4 (x = 0.2), its midpoint at 0.05: colliding for x in [0.07, 0.16].
    let corner = Rect::from_corners(DVec2::new(0.11, 0.03), DVec2::new(0.12, 1.0));
    for obstacle in [0, 1] {
        let mut set = ObstacleSet::new();
        if obstacle == 0 {
            set.push(RectObstacle::new(wall));
        } else {
            set.push(DefenseAreaObstacle::with_margin(corner, 0.05));
        }
        let (traj, info) = direct_stepping(&req, &set);
        // The constructed case: no step and no midpoint between steps collides ...
        let steps: Vec<DVec2> = (0..=30)
            .map(|k| traj.position(k as f64 * params.collision_step))
            .collect();
        for w in steps.windows(2) {
            for p in [w[0], w[1], 0.5 * (w[0] + w[1])] {
                assert_no_collision(&set, p);
            }
        }
        // ... but the true motion does, between steps 1 and 2 (wall) or 3 and 4 (margin).
        let verdicts = step_verdicts(&traj, &set, &params);
        let k = if obstacle == 0 { 2 } else { 4 };
        assert_eq!(verdicts[k], Step::Hit, "{verdicts:?}");
        assert!(
            agrees(&info, &traj, &verdicts, &params),
            "{info:?} {verdicts:?}"
        );
        assert!((info.first_collision_time.unwrap() - k as f64 * 0.1).abs() < 1e-9);
    }
}

fn assert_no_collision(set: &ObstacleSet, p: DVec2) {
    assert!(!set.colliding(p, 0.0), "{p:?} collides");
}

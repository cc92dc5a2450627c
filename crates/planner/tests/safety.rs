//! The safety verdict in the dangerous cases (section 2.6 and the verdict documented on
//! `Safety`): a start inside an obstacle, every step colliding. Each case is constructed
//! and checked by computations written here (distances sampled along the returned
//! trajectory), not by the planner's own stepping.

use sslplan_planner::{
    CircleObstacle, FieldBorderObstacle, ObstacleKind, ObstacleSet, OpponentObstacle, PlanRequest,
    Planner, PlannerParams, Safety,
};
use sslplan_trajectory::{Composed2d, Limits};
use sslplan_world::{DVec2, Field, ROBOT_RADIUS};

fn lim() -> Limits {
    Limits::new(3.0, 3.0).unwrap()
}

fn field_only() -> ObstacleSet {
    let mut s = ObstacleSet::new();
    s.push(FieldBorderObstacle::new(
        Field::DIVISION_A.playing_area(),
        ROBOT_RADIUS,
    ));
    s
}

/// Whether the trajectory is closer to `center` after the first collision step (0.1 s)
/// than at its start: it drives deeper into a circle around `center`.
fn drives_deeper(traj: &Composed2d, center: DVec2) -> bool {
    (traj.position(0.1) - center).length() < (traj.position(0.0) - center).length()
}

/// A robot inside an opponent's circle, moving towards the opponent at `speed`, sent to a
/// destination beyond it.
fn plan_inside_opponent(speed: f64) -> (sslplan_planner::PlanResult, DVec2) {
    let mut set = field_only();
    let opp = DVec2::new(0.0, 0.0);
    set.push(OpponentObstacle::new(opp, DVec2::ZERO));
    let start = DVec2::new(-0.15, 0.0);
    let req = PlanRequest::new(
        0,
        start,
        DVec2::new(speed, 0.0),
        DVec2::new(2.0, 0.0),
        lim(),
    );
    let r = Planner::default().plan(&req, &set).unwrap();
    (r, opp)
}

#[test]
fn driving_into_an_obstacle_at_speed_brakes() {
    let (r, opp) = plan_inside_opponent(2.5);
    // The constructed case: inside, and no trajectory can turn round within 0.1 s at 2.5 m/s.
    assert!((r.start_pos - opp).length() < OpponentObstacle::DEFAULT_RADIUS);
    assert!(drives_deeper(&r.trajectory, opp));
    assert!(r.collision.front_collision_duration > 0.0 || r.collision.always_colliding);
    match r.safety {
        Safety::EmergencyBrake {
            time_to_collision,
            kind,
        } => {
            assert_eq!(time_to_collision, 0.0);
            assert_eq!(kind, ObstacleKind::Opponent);
        }
        other => panic!("expected the emergency brake, got {other:?}"),
    }
}

#[test]
fn driving_into_an_obstacle_slowly_is_held_to_the_brake_speed() {
    let params = PlannerParams::default();
    let (r, opp) = plan_inside_opponent(0.6);
    assert!(drives_deeper(&r.trajectory, opp), "{:?}", r.trajectory);
    match r.safety {
        Safety::ReduceSpeed {
            vmax,
            time_to_collision,
            ..
        } => {
            assert!(vmax <= params.emergency_brake_speed + 1e-12, "{vmax}");
            assert!(vmax <= params.slow_down_factor * lim().vmax + 1e-12);
            assert_eq!(time_to_collision, 0.0);
        }
        other => panic!("expected a slow-down, got {other:?}"),
    }
}

#[test]
fn a_start_inside_with_a_way_out_drives_out_freely() {
    // At rest inside the opponent's circle, off its center: the fastest way out leads away.
    let mut set = field_only();
    let opp = DVec2::new(0.1, 0.0);
    set.push(OpponentObstacle::new(opp, DVec2::ZERO));
    let req = PlanRequest::new(0, DVec2::ZERO, DVec2::ZERO, DVec2::new(-2.0, 0.0), lim());
    let r = Planner::default().plan(&req, &set).unwrap();
    assert!(r.collision.front_collision_duration > 0.0);
    assert!(!drives_deeper(&r.trajectory, opp));
    // Independent: it is out of the circle within 0.5 s and never comes back.
    let out_at = (0..=500)
        .map(|k| k as f64 * 1e-3)
        .find(|&t| (r.trajectory.position(t) - opp).length() >= OpponentObstacle::DEFAULT_RADIUS)
        .expect("leaves the circle");
    assert!((0..=3000).all(|k| {
        let t = out_at + k as f64 * 1e-3;
        (r.trajectory.position(t) - opp).length() >= OpponentObstacle::DEFAULT_RADIUS - 1e-9
    }));
    assert_eq!(r.safety, Safety::Free);
}

/// A robot inside a large static circle that also holds its destination: no trajectory
/// leaves it within the lookahead.
#[test]
fn every_step_colliding_brakes_at_speed_and_is_held_slow_otherwise() {
    let params = PlannerParams::default();
    let center = DVec2::new(0.0, 0.0);
    let radius = 3.0;
    for (speed, brake) in [(2.0, true), (0.5, false)] {
        let mut set = field_only();
        set.push(CircleObstacle::new(center, radius));
        let req = PlanRequest::new(
            0,
            DVec2::new(-0.5, 0.0),
            DVec2::new(0.0, speed),
            DVec2::new(0.5, 0.3),
            lim(),
        );
        let r = Planner::default().plan(&req, &set).unwrap();
        // Independent: every point of the checked part lies in the circle.
        let t_end = r.trajectory.total_time().min(params.collision_lookahead);
        assert!((0..=1000).all(|k| {
            let t = t_end * k as f64 / 1000.0;
            (r.trajectory.position(t) - center).length() < radius
        }));
        assert!(r.collision.always_colliding);
        match (r.safety, brake) {
            (Safety::EmergencyBrake { kind, .. }, true) => assert_eq!(kind, ObstacleKind::Static),
            (Safety::ReduceSpeed { vmax, kind, .. }, false) => {
                assert!(vmax <= params.emergency_brake_speed + 1e-12);
                assert_eq!(kind, ObstacleKind::Static);
            }
            (other, _) => panic!("speed {speed}: unexpected verdict {other:?}"),
        }
    }
}

/// The plan of robot 0 from `start` at `vel` to `dest` against one opponent driving from
/// `opp0` at the constant velocity `opp_v` (m, m/s), with `params`.
fn plan_against_opponent(
    params: PlannerParams,
    (opp0, opp_v): (DVec2, DVec2),
    (start, vel, dest): (DVec2, DVec2, DVec2),
) -> sslplan_planner::PlanResult {
    let mut set = field_only();
    let mut opp = OpponentObstacle::new(opp0, opp_v);
    opp.horizon = 3.0;
    opp.acc = 0.0;
    set.push(opp);
    let req = PlanRequest::new(0, start, vel, dest, lim());
    Planner::new(params).plan(&req, &set).unwrap()
}

/// Ours below the emergency brake speed, head-on against a fast opponent (constant
/// velocity): the closing speed at the contact, computed here from the plan and the
/// opponent's line, is above the crash speed and the contact is sooner than the time to
/// shed the excess plus the margin, so the robot brakes; with the rule off it only slows.
#[test]
fn a_fast_closing_opponent_brakes_a_slow_robot() {
    let (opp0, opp_v) = (DVec2::new(0.6, 0.0), DVec2::new(-2.5, 0.0));
    let plan = |params: PlannerParams| {
        let track = (
            DVec2::new(-0.5, 0.0),
            DVec2::new(0.8, 0.0),
            DVec2::new(2.0, 0.0),
        );
        plan_against_opponent(params, (opp0, opp_v), track)
    };
    let params = PlannerParams::default();
    assert!(0.8 < params.emergency_brake_speed);
    let r = plan(params);
    let t = r
        .collision
        .first_collision_time
        .expect("an unavoidable contact");
    assert!(t > params.emergency_brake_time, "{t}");
    // The line of centres one 0.1 s step before the contact (at it they may overlap).
    let tb = t - 0.1;
    let n = (opp0 + opp_v * tb - r.trajectory.position(tb)).normalize();
    let closing = (r.trajectory.velocity(t) - opp_v).dot(n);
    let excess = closing - params.moving_brake_closing_speed;
    assert!(
        excess > 0.0 && t <= excess / lim().amax + params.moving_brake_margin,
        "t {t} closing {closing} v {:?} safety {:?}",
        r.trajectory.velocity(t),
        r.safety
    );
    assert!(matches!(
        r.safety,
        Safety::EmergencyBrake {
            kind: ObstacleKind::Opponent,
            ..
        }
    ));
    let mut off = params;
    off.moving_brake_closing_speed = 1e3;
    assert!(
        matches!(plan(off).safety, Safety::ReduceSpeed { .. }),
        "{:?}",
        plan(off).safety
    );
}

/// Ours: a fast opponent (constant velocity) that passes our straight line closer than the
/// near-miss clearance but clear of its circle. Computed here: the plan is the direct one
/// without a collision, its closest approach to the opponent's centre (sampled finely) lies
/// between the circle's radius and the radius plus `moving_brake_clearance`, at a closing
/// speed above the crash speed and within the time to shed the excess plus the margin: the
/// robot brakes; with the clearance 0 it drives on.
#[test]
fn a_near_miss_at_a_high_closing_speed_brakes() {
    let (opp0, opp_v) = (DVec2::new(1.2, 0.27), DVec2::new(-2.0, 0.0));
    let plan = |params: PlannerParams| {
        let track = (
            DVec2::new(-1.0, 0.0),
            DVec2::new(2.5, 0.0),
            DVec2::new(2.0, 0.0),
        );
        plan_against_opponent(params, (opp0, opp_v), track)
    };
    let mut params = PlannerParams::default();
    params.moving_brake_clearance = sslplan_planner::MOVING_BRAKE_CLEARANCE_LIVE;
    let mut off = params;
    off.moving_brake_clearance = 0.0;
    let free = plan(off);
    assert_eq!(
        free.collision.first_collision_time, None,
        "{:?}",
        free.collision
    );
    assert_eq!(free.safety, Safety::Free);
    let r = plan(params);
    let (mut closest, mut t_closest) = (f64::INFINITY, 0.0);
    for k in 0..=30_000 {
        let t = k as f64 * 1e-4;
        let d = (opp0 + opp_v * t - r.trajectory.position(t)).length();
        if d < closest {
            (closest, t_closest) = (d, t);
        }
    }
    let radius = OpponentObstacle::DEFAULT_RADIUS;
    assert!(
        closest > radius && closest < radius + params.moving_brake_clearance,
        "{closest}"
    );
    let n = (opp0 + opp_v * (t_closest - 0.1) - r.trajectory.position(t_closest - 0.1)).normalize();
    let closing = (r.trajectory.velocity(t_closest) - opp_v).dot(n);
    let excess = closing - params.moving_brake_closing_speed;
    assert!(excess > 0.0 && t_closest <= excess / lim().amax + params.moving_brake_margin);
    assert!(
        matches!(
            r.safety,
            Safety::EmergencyBrake {
                kind: ObstacleKind::Opponent,
                ..
            }
        ),
        "{:?}",
        r.safety
    );
}

/// Robot 5 at 2.5 m/s along y = 0 from (-0.6, 0) towards (3, 0), past robot 1 of lower
/// priority driving `lower` (on its way). Returns robot 5's plan.
fn plan_past_a_lower_robot(lower: Composed2d) -> sslplan_planner::PlanResult {
    use sslplan_planner::OwnRobotObstacle;
    let mut set = field_only();
    set.push(OwnRobotObstacle::new(1, lower, 0.0).with_priority(1));
    let (start, dest) = (DVec2::new(-0.6, 0.0), DVec2::new(3.0, 0.0));
    let req = PlanRequest::new(5, start, DVec2::new(2.5, 0.0), dest, lim()).with_priority(5);
    Planner::default().plan(&req, &set).unwrap()
}

/// Robot 1's trajectory from `a` at `vel` to `b` at no more than `vmax` (m, m/s).
fn lower_robot(a: DVec2, vel: DVec2, b: DVec2, vmax: f64) -> Composed2d {
    let limits = Limits::new(vmax, 3.0).unwrap();
    Composed2d::single(sslplan_trajectory::Traj2d::new(a, vel, b, limits).unwrap())
}

/// Closest approach (m) of the centres of `a` and `b` over `0..=horizon` s (every 1 ms),
/// and when (s).
fn closest_approach(a: &Composed2d, b: &Composed2d, horizon: f64) -> (f64, f64) {
    (0..=(horizon * 1000.0) as usize)
        .map(|i| {
            let t = i as f64 * 1e-3;
            ((a.position(t) - b.position(t)).length(), t)
        })
        .fold((f64::INFINITY, 0.0), |m, x| if x.0 < m.0 { x } else { m })
}

#[test]
fn a_lower_robot_within_reach_is_not_neglected() {
    // Robot 1 crosses slowly 1 m ahead: robot 5 would be on it within 0.4 s, too soon for
    // robot 1 to get out of the way, so robot 5 goes round it.
    let (a, b) = (DVec2::new(0.4, -0.1), DVec2::new(0.4, 0.3));
    let crossing = lower_robot(a, DVec2::new(0.0, 0.3), b, 0.3);
    let straight = lower_robot(
        DVec2::new(-0.6, 0.0),
        DVec2::new(2.5, 0.0),
        DVec2::new(3.0, 0.0),
        3.0,
    );
    let (d, _) = closest_approach(&straight, &crossing, 1.0);
    assert!(
        d < 2.0 * ROBOT_RADIUS,
        "the straight path meets robot 1: {d} m"
    );
    let r = plan_past_a_lower_robot(crossing);
    assert!(r.intermediate_destination.is_some(), "robot 5 goes round");
    let (d, t) = closest_approach(&r.trajectory, &crossing, 3.0);
    assert!(d >= 2.0 * ROBOT_RADIUS, "closest {d} m at {t} s");
}

#[test]
fn the_priority_map_neglects_a_lower_robot_for_the_path_but_brakes_for_it() {
    // Robot 1 comes head-on at 2 m/s from 4.5 m away: out of reach within the slow-down
    // time, so the path neglects it, but at 4.5 m/s closing the contact (about 0.85 s
    // ahead) is sooner than shedding the closing speed takes: the verdict brakes.
    let head_on = lower_robot(
        DVec2::new(3.9, 0.0),
        DVec2::new(-2.0, 0.0),
        DVec2::new(-3.0, 0.0),
        2.0,
    );
    let r = plan_past_a_lower_robot(head_on);
    assert!(
        r.intermediate_destination.is_none(),
        "the path neglects robot 1"
    );
    let (d, t) = closest_approach(&r.trajectory, &head_on, 3.0);
    assert!(
        d < 2.0 * ROBOT_RADIUS && t < 1.2,
        "the straight path meets it: {d} m at {t} s"
    );
    assert!(
        matches!(
            r.safety,
            Safety::EmergencyBrake {
                kind: ObstacleKind::OwnRobot,
                ..
            }
        ),
        "{:?}",
        r.safety
    );
}

#[test]
fn the_priority_map_drives_on_past_a_lower_robot_that_is_out_of_the_way() {
    // Robot 1 crosses beyond the destination: the straight path stays clear of it.
    let (a, b) = (DVec2::new(4.0, -0.3), DVec2::new(4.0, 0.3));
    let crossing = lower_robot(a, DVec2::new(0.0, 0.3), b, 0.3);
    let r = plan_past_a_lower_robot(crossing);
    assert!(r.intermediate_destination.is_none());
    let (d, _) = closest_approach(&r.trajectory, &crossing, 3.0);
    assert!(d > 2.0 * ROBOT_RADIUS + 0.2, "closest {d}");
    assert_eq!(r.safety, Safety::Free);
}

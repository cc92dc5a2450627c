//! Hand-built situations of the planner issue, checked by independent computations (dense
//! sampling of the returned trajectory against the obstacles' own geometry).

use sslplan_planner::{
    CandidateKind, DefenseAreaObstacle, FieldBorderObstacle, ObstacleSet, OpponentObstacle,
    OwnRobotObstacle, PlanError, PlanRequest, Planner, PlannerParams, Shape,
};
use sslplan_trajectory::{Composed2d, Limits, Traj2d};
use sslplan_world::constellation::random;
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

/// Smallest distance (m) between the trajectory and `other(t)` over `[0, t_end]`, sampled
/// every millisecond.
fn min_distance(traj: &Composed2d, other: impl Fn(f64) -> DVec2, t_end: f64) -> f64 {
    let mut d = f64::INFINITY;
    let mut t = 0.0;
    while t <= t_end {
        d = d.min((traj.position(t) - other(t)).length());
        t += 1e-3;
    }
    d
}

/// Time (s) of the time-optimal 1D motion over `d` (m) to rest, starting at `v0` (m/s)
/// towards the target (`0 <= v0 <= vmax`, not too fast to stop): accelerate to the peak
/// speed, cruise at `vmax` if reached, decelerate.
fn optimal_1d_time(d: f64, v0: f64, vmax: f64, amax: f64) -> f64 {
    // Peak speed of the triangle: (vp^2 - v0^2) / 2a + vp^2 / 2a = d.
    let vp = (amax * d + 0.5 * v0 * v0).sqrt();
    if vp <= vmax {
        (vp - v0) / amax + vp / amax
    } else {
        let ramps = (vmax * vmax - v0 * v0) / (2.0 * amax) + vmax * vmax / (2.0 * amax);
        (vmax - v0) / amax + vmax / amax + (d - ramps) / vmax
    }
}

#[test]
fn free_field_gives_the_time_optimal_straight_trajectory() {
    let mut planner = Planner::default();
    let (pos, dest) = (DVec2::new(-2.0, -1.0), DVec2::new(2.5, 1.5));
    let dir = (dest - pos).normalize();
    for v0 in [0.0, 0.5, 2.9] {
        // Start moving towards the destination: the optimum is the 1D one along the line.
        let req = PlanRequest::new(0, pos, dir * v0, dest, lim());
        let r = planner.plan(&req, &field_only()).unwrap();
        assert_eq!(r.kind, CandidateKind::Direct);
        assert_eq!(r.intermediate_destination, None);
        assert_eq!(r.counters.trajectories_generated, 1);
        assert_eq!(r.penalty.total, r.penalty.total_time);
        assert_eq!(r.safety, sslplan_planner::Safety::Free);
        let t = &r.trajectory;
        let want = optimal_1d_time((dest - pos).length(), v0, 3.0, 3.0);
        assert!(
            (t.total_time() - want).abs() < 1e-6,
            "{} vs {want}",
            t.total_time()
        );
        // Independent: on the straight line, within the limits, at rest on the destination.
        let n = 2000;
        let h = t.total_time() / n as f64;
        for k in 0..=n {
            let s = t.state(k as f64 * h);
            let off_line = (s.pos - pos).perp_dot(dir).abs();
            assert!(off_line < 1e-9, "{off_line} m off the line");
            assert!(s.vel.length() <= 3.0 + 1e-9);
            if k > 0 {
                let dv = (s.vel - t.state((k - 1) as f64 * h).vel).length() / h;
                assert!(dv <= 3.0 + 1e-6, "acceleration {dv}");
            }
        }
        assert!((t.position(0.0) - pos).length() < 1e-12);
        assert!((t.velocity(0.0) - dir * v0).length() < 1e-9);
        let end = t.state(t.total_time());
        assert!((end.pos - dest).length() < 1e-9 && end.vel.length() < 1e-9);
    }
}

#[test]
fn a_robot_in_the_way_gives_a_detour_around_it() {
    let mut set = field_only();
    let opp = DVec2::new(0.0, 0.0);
    set.push(OpponentObstacle::new(opp, DVec2::ZERO));
    let mut planner = Planner::default();
    let req = PlanRequest::new(
        0,
        DVec2::new(-2.0, 0.0),
        DVec2::ZERO,
        DVec2::new(2.0, 0.0),
        lim(),
    );
    let r = planner.plan(&req, &set).unwrap();
    assert_ne!(r.kind, CandidateKind::Direct);
    assert!(r.intermediate_destination.is_some());
    assert!(r.collision.first_collision_time.is_none());
    assert!((r.trajectory.target() - req.dest).length() < 1e-9);
    // Independent: the robot bodies never touch.
    let d = min_distance(&r.trajectory, |_| opp, r.trajectory.total_time());
    assert!(d >= 2.0 * ROBOT_RADIUS, "closest approach {d}");
}

#[test]
fn start_inside_an_obstacle_leaves_it_quickly_with_the_front_collision_it_has() {
    let mut set = field_only();
    let opp = DVec2::new(0.08, 0.0);
    let radius = OpponentObstacle::DEFAULT_RADIUS;
    set.push(OpponentObstacle::new(opp, DVec2::ZERO));
    let mut planner = Planner::default();
    let params = *planner.params();
    let req = PlanRequest::new(0, DVec2::ZERO, DVec2::ZERO, DVec2::new(3.0, 0.0), lim());
    let r = planner.plan(&req, &set).unwrap();
    let traj = &r.trajectory;
    let outside = |p: DVec2| (p - opp).length() >= radius;
    // Independent: the front collision lasts until the first step whose motion since the
    // step before (sampled densely, ends included) lies outside the opponent's reach
    // circle at that step (the swept check). The opponent stands: its circle has grown
    // over its 0.1 s horizon by step 1 and stays so.
    let dt = params.collision_step;
    let reach = radius + 0.5 * OpponentObstacle::DEFAULT_ACC * 0.1 * 0.1;
    let chord_outside = |k: usize| {
        let (a, b) = (
            traj.position((k - 1) as f64 * dt),
            traj.position(k as f64 * dt),
        );
        (0..=1000).all(|i| (a.lerp(b, i as f64 / 1000.0) - opp).length() >= reach)
    };
    assert!(!outside(traj.position(0.0)));
    let free_step = (1..=30).find(|&k| chord_outside(k)).expect("it leaves");
    assert!(
        (r.collision.front_collision_duration - free_step as f64 * dt).abs() < 1e-9,
        "{:?}, free from step {free_step}",
        r.collision
    );
    // Eq. (5) with the configured factor.
    let want = params.front_collision_factor * free_step as f64 * dt;
    assert!((r.penalty.front_collision - want).abs() < 1e-9);
    // Leaving takes at least the time to cover the 0.105 m to the edge from rest at amax,
    // and the planner needs little more (sideways: 0.167 m, 0.33 s).
    let exit = (0..=1000)
        .map(|k| k as f64 * 1e-3)
        .find(|&t| outside(traj.position(t)))
        .expect("out within 1 s");
    let physical = (2.0 * (radius - 0.08) / 3.0).sqrt();
    assert!(
        exit >= physical - 1e-3 && exit <= 0.6,
        "exit after {exit} s"
    );
}

#[test]
fn destination_inside_a_robot_moves_to_the_nearest_free_point() {
    let params = PlannerParams::default();
    let clearance = params.destination_clearance;
    let dest = DVec2::new(2.0, 0.0);
    // Off center: the nearest free point lies radially beyond the destination.
    let center = dest + DVec2::new(0.05, 0.03);
    let mut set = field_only();
    set.push(OwnRobotObstacle::standing(3, center));
    let radius = match set.entries()[1].shape_at(0.0) {
        Shape::Circle { radius, .. } => radius,
        s => panic!("a standing robot is a circle, got {s:?}"),
    };
    let mut planner = Planner::new(params);
    let start = DVec2::new(0.5, 0.0);
    let req = PlanRequest::new(0, start, DVec2::ZERO, dest, lim());
    let r = planner.plan(&req, &set).unwrap();
    let want = center + (dest - center).normalize() * (radius + clearance);
    assert!(
        (r.trajectory.target() - want).length() < 1e-9,
        "{:?}",
        r.dest
    );
    assert!(r.collision.back_collision_duration == 0.0);
    assert!(r.collision.first_collision_time.is_none());
    // On the center: the side facing the robot.
    let mut set = field_only();
    set.push(OwnRobotObstacle::standing(3, dest));
    let r = planner.plan(&req, &set).unwrap();
    let want = dest + (start - dest).normalize() * (radius + clearance);
    assert!(
        (r.trajectory.target() - want).length() < 1e-9,
        "{:?}",
        r.dest
    );
    // A robot crossing the destination does not move it (it would drag the goal along).
    let mut set = field_only();
    set.push(OpponentObstacle::new(dest, DVec2::new(0.0, 1.0)));
    let r = planner.plan(&req, &set).unwrap();
    assert!((r.trajectory.target() - dest).length() < 1e-9);
    // Its own obstacle does not move the destination; once the blocker is gone, the
    // requested point is the destination again.
    let mut set = field_only();
    set.push(OwnRobotObstacle::standing(0, dest));
    let r = planner.plan(&req, &set).unwrap();
    assert!((r.trajectory.target() - dest).length() < 1e-9);
}

#[test]
fn destination_in_the_defense_area_or_off_the_field_is_projected() {
    let f = Field::DIVISION_A;
    let mut set = field_only();
    set.push(DefenseAreaObstacle::new(f.own_defense_area()));
    let mut planner = Planner::default();
    let inside = DVec2::new(-5.5, 0.3);
    let r = planner
        .plan(
            &PlanRequest::new(0, DVec2::new(-3.0, 0.0), DVec2::ZERO, inside, lim()),
            &set,
        )
        .unwrap();
    let grown = f
        .own_defense_area()
        .grown(DefenseAreaObstacle::DEFAULT_MARGIN);
    assert!(!grown.contains(r.dest), "{:?}", r.dest);
    assert!((r.trajectory.target() - r.dest).length() < 1e-9);
    // Nearest side: the front edge at x = -4.2 + margin.
    assert!((r.dest.x - (-4.2 + DefenseAreaObstacle::DEFAULT_MARGIN)).abs() < 0.02);
    let off = DVec2::new(1.0, 7.0);
    let r = planner
        .plan(
            &PlanRequest::new(0, DVec2::ZERO, DVec2::ZERO, off, lim()),
            &set,
        )
        .unwrap();
    assert!(r.dest.y <= 4.5 - ROBOT_RADIUS + 1e-9 && (r.dest.x - 1.0).abs() < 1e-9);
}

#[test]
fn an_opponent_crossing_the_path_is_avoided_in_time() {
    let mut set = field_only();
    let (p0, v) = (DVec2::new(0.0, 1.75), DVec2::new(0.0, -1.5));
    let mut opp = OpponentObstacle::new(p0, v);
    opp.horizon = 3.0; // keep moving along its velocity over the lookahead
    opp.acc = 0.0;
    set.push(opp);
    let mut planner = Planner::default();
    let req = PlanRequest::new(
        0,
        DVec2::new(-2.0, 0.0),
        DVec2::ZERO,
        DVec2::new(2.0, 0.0),
        lim(),
    );
    let direct = Composed2d::single(Traj2d::new(req.pos, req.vel, req.dest, lim()).unwrap());
    assert!(min_distance(&direct, |t| p0 + v * t, 3.0) < 2.0 * ROBOT_RADIUS);
    let r = planner.plan(&req, &set).unwrap();
    assert!(r.collision.first_collision_time.is_none());
    let d = min_distance(&r.trajectory, |t| p0 + v * t, 3.0);
    assert!(d >= 2.0 * ROBOT_RADIUS, "closest approach {d}");
}

/// Two of our robots swap places, each planning against the other's trajectory, robot 1
/// with the higher priority (it neglects robot 0, which yields).
#[test]
fn two_own_robots_swap_places_without_contact() {
    let dt = 0.01;
    let starts = [DVec2::new(-1.5, 0.0), DVec2::new(1.5, 0.02)];
    let dests = [starts[1], starts[0]];
    let mut planners = [Planner::default(), Planner::default()];
    let mut trajs = [
        Composed2d::single(Traj2d::new(starts[0], DVec2::ZERO, starts[0], lim()).unwrap()),
        Composed2d::single(Traj2d::new(starts[1], DVec2::ZERO, starts[1], lim()).unwrap()),
    ];
    let mut planned_at = [0.0f64; 2];
    let mut pos = starts;
    let mut vel = [DVec2::ZERO; 2];
    let mut reached = [None; 2];
    let mut closest = f64::INFINITY;
    let mut t = 0.0;
    while t < 10.0 && reached.iter().any(|r| r.is_none()) {
        let mut new = trajs;
        for i in 0..2 {
            let o = 1 - i;
            let mut set = field_only();
            set.push(
                OwnRobotObstacle::new(o as u32, trajs[o], t - planned_at[o])
                    .with_priority(o as u32),
            );
            let req = PlanRequest::new(i as u32, pos[i], vel[i], dests[i], lim())
                .with_priority(i as u32)
                .at_time(t);
            new[i] = planners[i].plan(&req, &set).unwrap().trajectory;
        }
        trajs = new;
        planned_at = [t; 2];
        for i in 0..2 {
            let s = trajs[i].state(dt);
            pos[i] = s.pos;
            vel[i] = s.vel;
            if reached[i].is_none() && pos[i].distance(dests[i]) < 0.05 && vel[i].length() < 0.1 {
                reached[i] = Some(t);
            }
        }
        closest = closest.min(pos[0].distance(pos[1]));
        t += dt;
    }
    assert!(reached.iter().all(|r| r.is_some()), "{reached:?}");
    assert!(closest >= 2.0 * ROBOT_RADIUS, "closest {closest}");
}

#[test]
fn the_intermediate_destination_stays_stable_in_a_static_scene() {
    let c = random(3);
    let mut set = ObstacleSet::new();
    constellation_obstacles(&c, &mut set);
    let mut planner = Planner::default();
    let (mut pos, mut vel) = (c.start, DVec2::ZERO);
    let (mut kept, mut searched) = (0, 0);
    let mut last = None;
    for k in 0..300 {
        let t = k as f64 * 0.01;
        let req = PlanRequest::new(0, pos, vel, c.dest, lim()).at_time(t);
        let r = planner.plan(&req, &set).unwrap();
        if let (Some(a), Some(b)) = (last, r.intermediate_destination) {
            searched += 1;
            if a == b {
                kept += 1;
            }
        }
        last = r.intermediate_destination;
        let s = r.trajectory.state(0.01);
        pos = s.pos;
        vel = s.vel;
    }
    assert!(searched > 20, "the scene should make the planner search");
    assert!(kept * 10 >= searched * 7, "kept {kept} of {searched}");
}

#[test]
fn bad_input_gives_errors_not_panics() {
    let mut planner = Planner::default();
    let set = field_only();
    let ok = PlanRequest::new(0, DVec2::ZERO, DVec2::ZERO, DVec2::X, lim());
    let mut r = ok;
    r.pos.x = f64::NAN;
    assert!(matches!(
        planner.plan(&r, &set),
        Err(PlanError::NonFinite { name: "pos.x", .. })
    ));
    let mut r = ok;
    r.vel.y = f64::INFINITY;
    assert!(planner.plan(&r, &set).is_err());
    let mut r = ok;
    r.dest.x = f64::NEG_INFINITY;
    assert!(planner.plan(&r, &set).is_err());
    let mut r = ok;
    r.limits = Limits {
        vmax: 0.0,
        amax: 3.0,
    };
    assert!(matches!(
        planner.plan(&r, &set),
        Err(PlanError::Trajectory(_))
    ));
    let mut r = ok;
    r.limits = Limits {
        vmax: 3.0,
        amax: -1.0,
    };
    assert!(planner.plan(&r, &set).is_err());
    assert!(planner.plan(&ok.at_time(f64::NAN), &set).is_err());
    let mut p = PlannerParams::default();
    p.collision_step = 0.0;
    assert!(matches!(
        Planner::new(p).plan(&ok, &set),
        Err(PlanError::InvalidParam { .. })
    ));
    for bad in [-0.1, f64::NAN] {
        let mut p = PlannerParams::default();
        p.moving_brake_margin = bad;
        assert!(matches!(
            Planner::new(p).plan(&ok, &set),
            Err(PlanError::InvalidParam {
                name: "moving_brake_margin",
                ..
            })
        ));
        let mut p = PlannerParams::default();
        p.moving_brake_closing_speed = bad;
        assert!(Planner::new(p).plan(&ok, &set).is_err());
    }
    // Errors have messages that name the value.
    let mut r = ok;
    r.pos.x = f64::NAN;
    let msg = planner.plan(&r, &set).unwrap_err().to_string();
    assert!(msg.contains("pos.x"), "{msg}");
    // After errors the planner still works.
    assert!(planner.plan(&ok, &set).is_ok());
}

#[test]
fn a_measurement_far_off_the_previous_plan_resets_the_state() {
    let set = field_only();
    let mut planner = Planner::default();
    let req = PlanRequest::new(0, DVec2::ZERO, DVec2::ZERO, DVec2::new(3.0, 0.0), lim());
    let r0 = planner.plan(&req.at_time(0.0), &set).unwrap();
    assert!(r0.state_reset);
    // Exactly on the plan 0.1 s later: the plan's state is used.
    let s = r0.trajectory.state(0.1);
    let on = PlanRequest::new(0, s.pos + DVec2::new(0.05, 0.0), s.vel, req.dest, lim());
    let r1 = planner.plan(&on.at_time(0.1), &set).unwrap();
    assert!(!r1.state_reset);
    assert!((r1.start_pos - s.pos).length() < 1e-12);
    // 0.2 m off: reset to the measurement.
    let s = r1.trajectory.state(0.1);
    let off = PlanRequest::new(0, s.pos + DVec2::new(0.0, 0.2), s.vel, req.dest, lim());
    let r2 = planner.plan(&off.at_time(0.2), &set).unwrap();
    assert!(r2.state_reset);
    assert_eq!(r2.start_pos, off.pos);
}

/// Huge, NaN and infinite values everywhere the public API takes numbers: request, obstacle
/// constructors and fields, limits, parameters. Every call returns (an error or a finite
/// trajectory), none panics or hangs.
#[test]
fn huge_nan_and_infinite_values_never_panic() {
    use sslplan_planner::{BallObstacle, BallRestrictionObstacle, CircleObstacle, RectObstacle};
    use sslplan_world::{BallModel, Rect};
    let bad = [
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        1e300,
        -1e300,
        2e6,
        1e6,
        -1e6 + 0.5,
        0.0,
    ];
    // Obstacles built from bad values, next to sane ones.
    let mut set = constellation_set();
    for &v in &bad {
        let p = DVec2::new(v, 0.5);
        set.push(OwnRobotObstacle::standing(7, p));
        set.push(OwnRobotObstacle::standing(8, DVec2::new(-1.0, v)).with_priority(1));
        let mut o = OpponentObstacle::new(p, DVec2::new(v, v));
        o.acc = v;
        o.horizon = v;
        o.radius = v;
        set.push(o);
        let m = BallModel {
            acc_slide: v,
            acc_roll: v,
            k_switch: v,
        };
        set.push(BallObstacle::new(&m, p, DVec2::new(v, -v)));
        set.push(CircleObstacle::new(p, v));
        set.push(BallRestrictionObstacle::new(p, v));
        set.push(RectObstacle::new(Rect::from_corners(p, DVec2::new(v, v))));
        set.push(DefenseAreaObstacle::with_margin(
            Rect::from_corners(DVec2::new(v, -1.0), DVec2::new(4.0, v)),
            v,
        ));
        let mut own = OwnRobotObstacle::standing(9, DVec2::new(0.3, 0.3));
        own.time_offset = v;
        own.margin_base = v;
        own.margin_per_speed = v;
        own.radius = v;
        set.push(own);
    }
    // Each planner sees the bad obstacles; a second set adds a bad field border.
    let mut with_border = constellation_set();
    for &v in &bad {
        with_border.push(FieldBorderObstacle::new(
            Rect::from_corners(DVec2::new(-v, -5.0), DVec2::new(v, 5.0)),
            v,
        ));
    }
    let check = |r: Result<sslplan_planner::PlanResult, PlanError>| {
        if let Ok(r) = r {
            let t = &r.trajectory;
            assert!(t.total_time().is_finite());
            for k in 0..=20 {
                let s = t.state(t.total_time() * k as f64 / 20.0);
                assert!(s.pos.is_finite() && s.vel.is_finite(), "{r:?}");
            }
            assert!(r.penalty.total.is_finite() && r.dest.is_finite());
        }
    };
    let base = PlanRequest::new(
        0,
        DVec2::new(-2.0, 0.0),
        DVec2::ZERO,
        DVec2::new(2.0, 0.3),
        lim(),
    );
    for obstacles in [&set, &with_border] {
        let mut planner = Planner::default();
        check(planner.plan(&base.at_time(0.0), obstacles));
        for &v in &bad {
            let mut time = 0.01;
            for field in 0..7 {
                let mut r = base;
                match field {
                    0 => r.pos.x = v,
                    1 => r.vel.y = v,
                    2 => r.dest.x = v,
                    3 => r.dest = DVec2::new(v, v),
                    4 => r.limits.vmax = v,
                    5 => r.limits.amax = v,
                    _ => time = v,
                }
                check(planner.plan(&r.at_time(time), obstacles));
                check(planner.plan(&r.at_time(time).with_debug(true), obstacles));
                check(planner.plan(&r, obstacles));
            }
        }
    }
    // Tiny limits (a first trajectory of ages) and tiny steps terminate.
    let mut r = base;
    r.limits = Limits {
        vmax: 1e-12,
        amax: 1e-12,
    };
    check(Planner::default().plan(&r, &set));
    for v in bad.iter().copied().chain([1e-300, 1e-9]) {
        let mut p = PlannerParams::default();
        p.switch_step = v;
        p.hysteresis_step = v;
        check(Planner::new(p).plan(&base.at_time(0.0), &set));
        let mut p = PlannerParams::default();
        p.distance_offset = v;
        p.distance_step = v;
        p.sampling = sslplan_planner::Sampling::Random;
        check(Planner::new(p).plan(&base, &set));
        let mut p = PlannerParams::default();
        p.collision_lookahead = v;
        p.hysteresis_bonus = v;
        p.collision_penalty = v;
        check(Planner::new(p).plan(&base, &set));
    }
}

/// A crowded constellation's obstacles (so that planning searches).
fn constellation_set() -> ObstacleSet {
    let mut set = ObstacleSet::new();
    constellation_obstacles(&random(3), &mut set);
    set.push(OpponentObstacle::new(DVec2::new(0.0, 0.1), DVec2::ZERO));
    set
}

/// The direct trajectory that continues the previous (direct) plan keeps the hysteresis grace
/// for a collision just uncovered at the end of the lookahead
/// (`PlannerParams::direct_continuation_grace`); without it (the paper) it loses eq. (2)
/// and a detour is taken.
#[test]
fn the_direct_continuation_keeps_the_grace_for_a_collision_at_the_lookahead_end() {
    use sslplan_planner::CircleObstacle;
    let field = field_only();
    let start = DVec2::new(-4.0, 0.0);
    let dest = DVec2::new(4.0, 0.0);
    for continuation_grace in [true, false] {
        let mut params = PlannerParams::default();
        params.direct_continuation_grace = continuation_grace;
        let mut planner = Planner::new(params);
        let req = PlanRequest::new(0, start, DVec2::ZERO, dest, lim());
        let r0 = planner.plan(&req.at_time(0.0), &field).unwrap();
        assert_eq!(r0.kind, CandidateKind::Direct);
        // One frame later an obstacle shows up where the plan is 2.9 s from then.
        let mut set = field_only();
        set.push(CircleObstacle::new(r0.trajectory.position(0.01 + 2.9), 0.1));
        let s = r0.trajectory.state(0.01);
        let req = PlanRequest::new(0, s.pos, s.vel, dest, lim()).at_time(0.01);
        let r1 = planner.plan(&req, &set).unwrap();
        if continuation_grace {
            assert_eq!(r1.kind, CandidateKind::Direct);
            let t_fc = r1.collision.first_collision_time.expect("collision kept");
            assert!(
                t_fc >= 3.0 - params.previous_collision_grace - 1e-9,
                "{t_fc}"
            );
            // The reported penalty is still eq. (6), with eq. (2).
            assert_eq!(r1.penalty.collision, params.collision_penalty);
        } else {
            assert_ne!(r1.kind, CandidateKind::Direct);
            assert!(r1.collision.first_collision_time.is_none());
        }
    }
}

/// Once a continuation with a graced collision is chosen, it is kept while the collision
/// comes closer down to `committed_collision_time` (ours); with that turned off the grace
/// ends with the last `previous_collision_grace` seconds of the lookahead.
#[test]
fn a_graced_continuation_stays_committed_while_its_collision_comes_closer() {
    use sslplan_planner::CircleObstacle;
    let start = DVec2::new(-5.5, 0.0);
    let dest = DVec2::new(5.5, 0.0);
    for commit in [true, false] {
        let mut params = PlannerParams::default();
        if !commit {
            params.committed_collision_time = 3.0;
        }
        let mut planner = Planner::new(params);
        let req = PlanRequest::new(0, start, DVec2::ZERO, dest, lim());
        let r0 = planner.plan(&req.at_time(0.0), &field_only()).unwrap();
        let mut set = field_only();
        // A large circle (a costly detour) entered 2.9 s after the next frame.
        let entry = r0.trajectory.position(0.01 + 2.9);
        set.push(CircleObstacle::new(entry + DVec2::new(0.75, 0.0), 0.8));
        // Follow the plans frame by frame; note the collision times of graced plans.
        let mut traj = r0.trajectory;
        let mut graced = Vec::new();
        for k in 1..=40 {
            let s = traj.state(0.01);
            let req = PlanRequest::new(0, s.pos, s.vel, dest, lim()).at_time(0.01 * k as f64);
            let r = planner.plan(&req, &set).unwrap();
            if let Some(t_fc) = r.collision.first_collision_time {
                graced.push(t_fc);
            }
            traj = r.trajectory;
        }
        let late = 3.0 - params.previous_collision_grace - 1e-9;
        assert!(!graced.is_empty());
        if commit {
            // Kept below the last 0.2 s, but never below the committed time.
            assert!(graced.iter().any(|&t| t < late), "{graced:?}");
            assert!(graced.iter().all(|&t| t >= 2.5 - 1e-9), "{graced:?}");
        } else {
            assert!(graced.iter().all(|&t| t >= late), "{graced:?}");
        }
    }
}

/// A circle drifting at constant velocity (m, m/s), given relative to the frame it was
/// built in.
#[derive(Debug)]
struct Drifting {
    center: DVec2,
    vel: DVec2,
    radius: f64,
}

impl sslplan_planner::Obstacle for Drifting {
    fn shape_at(&self, t: f64) -> sslplan_planner::Shape {
        sslplan_planner::Shape::Circle {
            center: self.center + self.vel * t,
            radius: self.radius,
        }
    }
    fn kind(&self) -> sslplan_planner::ObstacleKind {
        sslplan_planner::ObstacleKind::Opponent
    }
}

/// The committed grace covers only obstacles at rest (ours): with a moving obstacle the
/// grace ends with the last `previous_collision_grace` seconds of the lookahead, unless
/// `committed_moving_obstacles` is set.
#[test]
fn a_collision_with_a_moving_obstacle_is_not_committed_to() {
    let start = DVec2::new(-5.5, 0.0);
    let dest = DVec2::new(5.5, 0.0);
    let vel = DVec2::new(0.0, 0.05);
    for commit_moving in [false, true] {
        let mut params = PlannerParams::default();
        params.committed_moving_obstacles = commit_moving;
        let mut planner = Planner::new(params);
        let req = PlanRequest::new(0, start, DVec2::ZERO, dest, lim());
        let r0 = planner.plan(&req.at_time(0.0), &field_only()).unwrap();
        // A large circle entered 2.9 s after the next frame, drifting sideways slowly.
        let entry = r0.trajectory.position(0.01 + 2.9);
        let center0 = entry + DVec2::new(0.75, 0.0) - vel * (0.01 + 2.9);
        let mut traj = r0.trajectory;
        let mut graced = Vec::new();
        for k in 1..=40 {
            let now = 0.01 * k as f64;
            let mut set = field_only();
            set.push(Drifting {
                center: center0 + vel * now,
                vel,
                radius: 0.8,
            });
            let s = traj.state(0.01);
            let req = PlanRequest::new(0, s.pos, s.vel, dest, lim()).at_time(now);
            let r = planner.plan(&req, &set).unwrap();
            if let Some(t_fc) = r.collision.first_collision_time {
                assert!(r.collision.first_collision_moving);
                graced.push(t_fc);
            }
            traj = r.trajectory;
        }
        let late = 3.0 - params.previous_collision_grace - 1e-9;
        assert!(!graced.is_empty());
        if commit_moving {
            assert!(graced.iter().any(|&t| t < late), "{graced:?}");
        } else {
            assert!(graced.iter().all(|&t| t >= late), "{graced:?}");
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

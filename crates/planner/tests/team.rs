//! The team planner against hand-built obstacle sets and the rules it promises: one plan
//! per request in request order, per-robot errors, HALT and STOP, own robots along their
//! plans.

use sslplan_planner::obstacle::{
    BallObstacle, BallRestrictionObstacle, DefenseAreaObstacle, FieldBorderObstacle, ObstacleSet,
    OpponentObstacle, OwnRobotObstacle,
};
use sslplan_planner::team::{MoveRequest, TeamModel, TeamPlanError, TeamPlanner};
use sslplan_planner::{PlanRequest, Planner, Safety};
use sslplan_world::{
    BallModel, BallSnapshot, DVec2, Field, GameState, RobotSnapshot, Team, WorldSnapshot,
    ROBOT_RADIUS,
};

fn world() -> WorldSnapshot {
    let mut w = WorldSnapshot::new(1.0, Field::DIVISION_A);
    w.robots = vec![
        RobotSnapshot::at_rest(Team::Blue, 0, DVec2::new(-3.0, 0.0)),
        RobotSnapshot::at_rest(Team::Blue, 1, DVec2::new(-3.0, 1.5)),
        RobotSnapshot::at_rest(Team::Blue, 2, DVec2::new(1.0, -2.0)),
        RobotSnapshot::at_rest(Team::Yellow, 0, DVec2::new(0.0, 0.0)),
        RobotSnapshot::at_rest(Team::Yellow, 3, DVec2::new(-1.0, 1.0))
            .with_vel(DVec2::new(0.0, -1.5)),
    ];
    w.ball = Some(BallSnapshot {
        pos: DVec2::new(2.0, 2.0),
        vel: DVec2::ZERO,
    });
    w
}

/// The obstacles blue should see in `world()` at its first call, written out by hand from
/// the documented rules (robot 2 is not requested, so it stands).
fn hand_built(m: &TeamModel, w: &WorldSnapshot) -> ObstacleSet {
    hand_built_with(m, w, None)
}

/// [`hand_built`] with robot 1 replaced by `robot1` when given.
fn hand_built_with(
    m: &TeamModel,
    w: &WorldSnapshot,
    robot1: Option<OwnRobotObstacle>,
) -> ObstacleSet {
    let f = w.field;
    let mut set = ObstacleSet::new();
    set.push(FieldBorderObstacle::new(f.playing_area(), ROBOT_RADIUS));
    set.push(DefenseAreaObstacle::new(f.own_defense_area()));
    set.push(DefenseAreaObstacle::new(f.opponent_defense_area()));
    for (id, pos) in [
        (0, w.robots[0].pos),
        (1, w.robots[1].pos),
        (2, w.robots[2].pos),
    ] {
        match robot1.filter(|_| id == 1) {
            Some(o) => set.push(o),
            None => set.push(OwnRobotObstacle::standing(id, pos)),
        }
    }
    set.push(OpponentObstacle::new(DVec2::ZERO, DVec2::ZERO));
    // Moving at 1.5 m/s, beyond the full-horizon speed: predicted 0.5 s ahead.
    let mut moving = OpponentObstacle::new(DVec2::new(-1.0, 1.0), DVec2::new(0.0, -1.5));
    moving.horizon = 0.5;
    set.push(moving);
    set.push(BallObstacle::new(
        &BallModel::default(),
        DVec2::new(2.0, 2.0),
        DVec2::ZERO,
    ));
    assert_eq!(
        m.opponent.moving_horizon, 0.5,
        "the hand-built set assumes the default"
    );
    set
}

#[test]
fn first_call_plans_as_a_planner_on_the_hand_built_obstacles() {
    let w = world();
    // Side by side: every robot against the same set (the order is the next test's).
    let mut model = TeamModel::default();
    model.priority_order = false;
    let mut team = TeamPlanner::new(Team::Blue, model).unwrap();
    let requests = [
        MoveRequest::new(0, DVec2::new(3.0, 0.0)),
        MoveRequest::new(1, DVec2::new(-1.0, -1.0)),
    ];
    let plans = team.plan(&w, &requests).to_vec();
    let set = hand_built(&model, &w);
    for (plan, req) in plans.iter().zip(&requests) {
        let r = w.robot(Team::Blue, req.id).unwrap();
        let mut single = Planner::new(model.planner);
        let pr = PlanRequest::new(req.id, r.pos, r.vel, req.dest, model.limits).at_time(w.time);
        let want = single.plan(&pr, &set).unwrap();
        let got = plan.result.as_ref().unwrap();
        assert_eq!(got.trajectory, want.trajectory, "robot {}", req.id);
        assert_eq!(got.intermediate_destination, want.intermediate_destination);
    }
}

#[test]
fn in_priority_order_each_robot_plans_against_the_plans_made_before_it() {
    // Robots 0 and 1 of `world()` swap places, so they cross; robot 1 (the higher priority,
    // section 2.6) plans first against the hand-built set, robot 0 against the same set
    // with robot 1 on its new plan as driven (its verdict applied along the path).
    let mut w = world();
    w.robots[0].pos = DVec2::new(-3.0, 0.0);
    w.robots[1].pos = DVec2::new(-1.0, 0.2);
    let model = TeamModel::default();
    assert!(model.priority_order, "the default");
    let mut team = TeamPlanner::new(Team::Blue, model).unwrap();
    let requests = [
        MoveRequest::new(0, DVec2::new(-1.0, 0.0)),
        MoveRequest::new(1, DVec2::new(-3.0, 0.2)),
    ];
    let plans = team.plan(&w, &requests).to_vec();
    let plan_of = |id: u32, set: &ObstacleSet| {
        let r = w.robot(Team::Blue, id).unwrap();
        let dest = requests[id as usize].dest;
        let pr = PlanRequest::new(id, r.pos, r.vel, dest, model.limits)
            .at_time(w.time)
            .with_priority(id);
        Planner::new(model.planner).plan(&pr, set).unwrap()
    };
    let first = plan_of(1, &hand_built(&model, &w));
    let got1 = plans[1].result.as_ref().unwrap();
    assert_eq!(got1.trajectory, first.trajectory);
    let mut moved =
        OwnRobotObstacle::new(1, first.with_verdict(first.trajectory, model.limits), 0.0);
    moved.margin_base = model.own_planned_margin;
    moved.margin_per_speed = model.own_margin_per_speed;
    let second = plan_of(0, &hand_built_with(&model, &w, Some(moved)));
    let got0 = plans[0].result.as_ref().unwrap();
    assert_eq!(got0.trajectory, second.trajectory);
    assert_eq!(
        got0.intermediate_destination,
        second.intermediate_destination
    );
    // Robot 1's entry after the call is its new plan.
    let entry = team.obstacles().entries().iter().find_map(|e| match e {
        sslplan_planner::ObstacleEntry::OwnRobot(o) if o.id == 1 => Some(*o),
        _ => None,
    });
    assert_eq!(entry, Some(moved));
}

#[test]
fn second_call_sees_the_first_plans_as_own_robot_trajectories() {
    let w1 = world();
    // Side by side, so that the set keeps the first plans (in order, each robot's entry
    // moves on to its new plan once it has planned).
    let mut model = TeamModel::default();
    model.priority_order = false;
    let mut team = TeamPlanner::new(Team::Blue, model).unwrap();
    let requests = [
        MoveRequest::new(0, DVec2::new(3.0, 0.0)),
        MoveRequest::new(1, DVec2::new(-1.0, -1.0)),
    ];
    let first = team.plan(&w1, &requests).to_vec();
    let mut w2 = w1.clone();
    w2.time += 0.25;
    team.plan(&w2, &requests);
    let own: Vec<_> = team
        .obstacles()
        .entries()
        .iter()
        .filter_map(|e| match e {
            sslplan_planner::ObstacleEntry::OwnRobot(o) => Some(*o),
            _ => None,
        })
        .collect();
    assert_eq!(own.len(), 3);
    for o in &own[..2] {
        let planned = first[o.id as usize].result.as_ref().unwrap();
        assert_eq!(o.trajectory, planned.trajectory, "robot {}", o.id);
        assert!((o.time_offset - 0.25).abs() < 1e-12);
        assert_eq!(o.margin_base, model.own_planned_margin);
    }
    // Robot 2 is not planned: it stands where it is with the standing margin.
    assert_eq!(own[2].id, 2);
    assert_eq!(own[2].trajectory.target(), w1.robots[2].pos);
    assert_eq!(own[2].margin_base, model.own_standing_margin);
}

#[test]
fn one_result_per_request_in_order_with_per_robot_errors() {
    let w = world();
    let mut team = TeamPlanner::new(Team::Blue, TeamModel::default()).unwrap();
    let requests = [
        MoveRequest::new(9, DVec2::new(0.0, 3.0)),
        MoveRequest::new(1, DVec2::new(0.0, 3.0)),
        MoveRequest::new(1, DVec2::new(0.0, -3.0)),
        MoveRequest::new(0, DVec2::new(f64::NAN, 0.0)),
    ];
    let plans = team.plan(&w, &requests);
    let ids: Vec<_> = plans.iter().map(|p| p.id).collect();
    assert_eq!(ids, [9, 1, 1, 0]);
    assert_eq!(plans[0].result, Err(TeamPlanError::NotSeen { id: 9 }));
    let p1 = plans[1].result.as_ref().unwrap();
    assert!((p1.trajectory.target() - DVec2::new(0.0, 3.0)).length() < 1e-9);
    assert_eq!(
        plans[2].result,
        Err(TeamPlanError::DuplicateRequest { id: 1 })
    );
    assert!(matches!(plans[3].result, Err(TeamPlanError::Plan(_))));
}

#[test]
fn invalid_snapshot_values_stop_every_robot() {
    for bad in [f64::NAN, f64::INFINITY, 1e9] {
        let mut w = world();
        w.robots[3].pos.x = bad;
        let mut team = TeamPlanner::new(Team::Blue, TeamModel::default()).unwrap();
        let plans = team.plan(&w, &[MoveRequest::new(0, DVec2::new(1.0, 1.0))]);
        assert!(
            matches!(plans[0].result, Err(TeamPlanError::InvalidSnapshot(_))),
            "{bad}: {:?}",
            plans[0].result
        );
    }
}

#[test]
fn halt_stops_every_robot_and_forgets_the_plans() {
    let mut w = world();
    let mut team = TeamPlanner::new(Team::Blue, TeamModel::default()).unwrap();
    let req = [MoveRequest::new(0, DVec2::new(3.0, 0.0))];
    assert!(team.plan(&w, &req)[0].result.is_ok());
    w.game = GameState::Halt;
    assert_eq!(team.plan(&w, &req)[0].result, Err(TeamPlanError::Halted));
    assert!(team.planner(0).unwrap().previous_trajectory().is_none());
}

#[test]
fn stop_keeps_destinations_off_the_ball_and_limits_the_speed() {
    let mut w = world();
    w.game = GameState::Stop;
    let model = TeamModel::default();
    let mut team = TeamPlanner::new(Team::Blue, model).unwrap();
    let ball = DVec2::new(2.0, 2.0);
    let req = [MoveRequest::new(2, ball + DVec2::new(0.0, -0.1))];
    let plan = team.plan(&w, &req)[0].result.clone().unwrap();
    let keep = model.stop_ball_radius + model.stop_destination_clearance;
    assert!(
        (plan.dest - ball).length() >= keep - 1e-9,
        "dest {:?}",
        plan.dest
    );
    // Sampled along the whole plan: never faster than the STOP limit.
    let t_end = plan.trajectory.total_time();
    let max_speed = (0..=1000)
        .map(|i| plan.trajectory.velocity(t_end * i as f64 / 1000.0).length())
        .fold(0.0, f64::max);
    assert!(max_speed <= model.stop_speed + 1e-9, "{max_speed}");
    let restricted = team.obstacles().entries().iter().any(|e| {
        matches!(e, sslplan_planner::ObstacleEntry::BallRestriction(b)
            if *b == BallRestrictionObstacle::new(ball, model.stop_ball_radius))
    });
    assert!(restricted, "STOP makes the ball a restricted circle");
}

#[test]
fn a_waived_slow_down_is_reported_free() {
    // Whatever the verdicts of a crowded crossing, a waived slow-down is never left as a
    // slow-down, and a reported slow-down was checked.
    let mut w = world();
    let mut team = TeamPlanner::new(Team::Blue, TeamModel::default()).unwrap();
    let req = [
        MoveRequest::new(0, DVec2::new(3.0, 1.0)),
        MoveRequest::new(1, DVec2::new(3.0, -1.0)),
    ];
    for _ in 0..50 {
        let plans = team.plan(&w, &req).to_vec();
        for p in &plans {
            let r = p.result.as_ref().unwrap();
            if p.slow_down_waived {
                assert_eq!(r.safety, Safety::Free);
            }
            let robot = w
                .robots
                .iter_mut()
                .find(|x| x.team == Team::Blue && x.id == p.id)
                .unwrap();
            let s = r.trajectory.state(0.02);
            robot.pos = s.pos;
            robot.vel = s.vel;
        }
        w.time += 0.02;
    }
}

#[test]
fn snapshot_round_trips_through_json() {
    let w = world();
    let json = serde_json::to_string(&w).unwrap();
    let back: WorldSnapshot = serde_json::from_str(&json).unwrap();
    assert_eq!(back, w);
}

#[test]
fn invalid_models_are_rejected_by_name() {
    let mut m = TeamModel::default();
    m.opponent.radius = f64::NAN;
    let e = TeamPlanner::new(Team::Yellow, m).unwrap_err();
    assert!(e.to_string().contains("opponent.radius"), "{e}");
    let mut m = TeamModel::default();
    m.ball.acc_roll = 0.0;
    let e = TeamPlanner::new(Team::Yellow, m).unwrap_err();
    assert!(e.to_string().contains("ball.acc_roll"), "{e}");
    let mut m = TeamModel::default();
    m.ball.k_switch = 1.5;
    assert!(m
        .validate()
        .unwrap_err()
        .to_string()
        .contains("ball.k_switch"));
}

//! Equation (8), pass targets around our robots, the grid and the situation format.

use sslplan_passing::grid::DEFAULT_CELL;
use sslplan_passing::targets::{candidates, is_receivable, PASSER_RADIUS};
use sslplan_passing::{
    best_pass_target, pass_targets, select_best, Grid, Rater, Rating, RatingError, Situation,
    Strategy,
};
use sslplan_world::{DVec2, Field};

fn rating(s_rgoal: f64, s_pass: f64) -> Rating {
    Rating {
        s_rgoal,
        s_pass,
        ..Rating::default()
    }
}

#[test]
fn equation_8_switches_between_strategies() {
    // no redirect possible anywhere: best pass
    let r = [rating(0.0, 0.3), rating(0.0, 0.9), rating(0.0, 0.5)];
    assert_eq!(select_best(&r), Some((1, Strategy::Pass)));
    // one small redirect chance beats every pass
    let r = [rating(0.0, 0.3), rating(0.0, 0.9), rating(0.01, 0.1)];
    assert_eq!(select_best(&r), Some((2, Strategy::RedirectGoal)));
    // among redirects the largest s_rgoal, whatever s_pass says
    let r = [rating(0.4, 0.1), rating(0.6, 0.0), rating(0.5, 0.9)];
    assert_eq!(select_best(&r), Some((1, Strategy::RedirectGoal)));
    assert_eq!(select_best(&[]), None);
}

fn situation(json: &str) -> Situation {
    serde_json::from_str(json).unwrap()
}

#[test]
fn equation_8_on_a_situation() {
    // the only receiver stands between ball and goal: every redirect angle is above 100 deg
    let s = situation(
        r#"{"field":"division_a","origin":[0,0],"ours":[{"id":3,"pos":[3,0]}],"opponents":[]}"#,
    );
    let rater = Rater::new(&s).unwrap();
    let targets = pass_targets(&rater, &s.ours);
    let (best, strategy) = best_pass_target(&targets).unwrap();
    assert_eq!(strategy, Strategy::Pass);
    assert_eq!(best.robot_id, 3);
    // a second receiver up front makes it a redirect goal, to that robot
    let s = situation(
        r#"{"field":"division_a","origin":[0,0],
            "ours":[{"id":3,"pos":[3,0]},{"id":7,"pos":[4.5,2.5]}],"opponents":[]}"#,
    );
    let rater = Rater::new(&s).unwrap();
    let (best, strategy) = best_pass_target(&pass_targets(&rater, &s.ours)).unwrap();
    assert_eq!(strategy, Strategy::RedirectGoal);
    assert_eq!(best.robot_id, 7);
    assert!(best.rating.s_rgoal > 0.0);
}

#[test]
fn pass_targets_are_receivable_and_best_of_their_robot() {
    let s = situation(
        r#"{"field":"division_b","origin":[0,0],
            "ours":[{"id":0,"pos":[0.1,0]},{"id":1,"pos":[3.5,0.4]},{"id":2,"pos":[-4.4,2.9]},
                    {"id":4,"pos":[-2,-1.5]}],
            "opponents":[{"pos":[1.5,0.2]},{"pos":[4.2,0]},{"pos":[-1,-1]}]}"#,
    );
    let rater = Rater::new(&s).unwrap();
    let f = Field::DIVISION_B;
    let targets = pass_targets(&rater, &s.ours);
    // robot 0 is the passer
    assert!(targets.iter().all(|t| t.robot_id != 0));
    assert!((s.ours[0].pos - s.origin).length() < PASSER_RADIUS);
    for t in &targets {
        let robot = s.ours.iter().find(|r| r.id == t.robot_id).unwrap();
        assert!((t.pos - robot.pos).length() <= 0.9 + 1e-9);
        assert!(f.playing_area().contains(t.pos));
        assert!(!f.own_defense_area().contains(t.pos));
        assert!(!f.opponent_defense_area().contains(t.pos));
        // no candidate of the same robot is better by the robot's own equation (8)
        let all: Vec<Rating> = candidates(&rater, robot.pos)
            .map(|p| rater.rate(p))
            .collect();
        if all.iter().any(|r| r.s_rgoal > 0.0) {
            assert!(all.iter().all(|r| r.s_rgoal <= t.rating.s_rgoal));
        } else {
            assert!(all.iter().all(|r| r.s_pass <= t.rating.s_pass));
        }
    }
    // robot 1 stands in the opponent defense area: some candidates are dropped
    assert!(candidates(&rater, s.ours[1].pos).count() < 1 + 3 * 12);
    assert!(!is_receivable(&rater, DVec2::new(4.0, 0.0)));
    assert_eq!(targets.len(), 3);
}

#[test]
fn grid_covers_division_a_and_par_equals_serial() {
    let s = situation(
        r#"{"field":"division_a","origin":[-1,0.5],"ours":[],
            "opponents":[{"pos":[2,1]},{"pos":[4,-1],"vel":[1,0]},{"pos":[5.9,0]}]}"#,
    );
    let rater = Rater::new(&s).unwrap();
    let grid = Grid::over(&Field::DIVISION_A, DEFAULT_CELL).unwrap();
    assert_eq!((grid.nx, grid.ny), (240, 180));
    assert!((grid.center(0, 0) - DVec2::new(-5.975, -4.475)).length() < 1e-12);
    assert!((grid.center(239, 179) - DVec2::new(5.975, 4.475)).length() < 1e-9);
    let mut serial = vec![Rating::default(); grid.len()];
    grid.rate_into(&rater, &mut serial);
    let par = grid.rate(&rater);
    assert_eq!(serial, par);
    for i in [0, 1234, 20000, grid.len() - 1] {
        assert_eq!(serial[i], rater.rate(grid.center_of(i)));
    }
    assert!(Grid::over(&Field::DIVISION_A, 0.0).is_err());
    assert!(Grid::over(&Field::DIVISION_A, f64::NAN).is_err());
}

#[test]
fn bad_situations_name_the_place() {
    let err = |json: &str| -> RatingError { situation(json).validate().unwrap_err() };
    let e = err(r#"{"field":"division_a","origin":[0,0],"opponents":[{"pos":[1000,0]}]}"#);
    assert!(e.to_string().starts_with("opponents[0].pos:"), "{e}");
    let e = err(r#"{"field":"division_b","origin":[5,0]}"#);
    assert!(e.to_string().starts_with("origin:"), "{e}");
    let e = err(
        r#"{"field":"division_a","origin":[0,0],"ours":[{"id":1,"pos":[1,1]},{"id":1,"pos":[2,2]}]}"#,
    );
    assert!(e.to_string().starts_with("ours[1].id:"), "{e}");
    let e = err(r#"{"field":"division_a","origin":[0,0],"params":{"w_min":2,"w_max":1}}"#);
    assert!(e.to_string().starts_with("params.w_max"), "{e}");
    let e =
        err(r#"{"field":"division_a","origin":[0,0],"opponents":[{"pos":[1,0],"vel":[99,0]}]}"#);
    assert!(e.to_string().starts_with("opponents[0].vel:"), "{e}");
    // unknown keys and wrong shapes are parse errors with line and column
    for bad in [
        r#"{"field":"division_c","origin":[0,0]}"#,
        r#"{"field":"division_a","origin":[0,0],"params":{"alpha_max":90}}"#,
        r#"{"field":"division_a","origin":[0]}"#,
    ] {
        let e = serde_json::from_str::<Situation>(bad).unwrap_err();
        assert!(e.line() >= 1 && e.column() >= 1, "{e}");
    }
    // a partial params object keeps the other defaults
    let s = situation(r#"{"field":"division_a","origin":[0,0],"params":{"alpha_max_deg":90}}"#);
    assert_eq!(s.params.alpha_max_deg, 90.0);
    assert_eq!(s.params.d_max_goal, 12.0);
}

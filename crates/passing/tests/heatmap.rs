//! Heatmap pictures: colours follow the values (green good, red bad), the CSV holds them.

use sslplan_passing::heatmap::{self, HeatmapScene};
use sslplan_passing::{best_pass_target, pass_targets, Grid, Rater, Score, Situation};
use sslplan_world::DVec2;

fn situation() -> Situation {
    serde_json::from_str(
        r#"{"field":"division_b","origin":[0,0],"ours":[{"id":2,"pos":[3,1.5]}],
            "opponents":[{"pos":[1.5,-1.5]}]}"#,
    )
    .unwrap()
}

#[test]
fn colours_follow_the_values() {
    let s = situation();
    let rater = Rater::new(&s).unwrap();
    let grid = Grid::over(&s.field_geometry(), 0.1).unwrap();
    let ratings = grid.rate(&rater);
    let targets = pass_targets(&rater, &s.ours);
    let scene = HeatmapScene {
        situation: &s,
        grid: &grid,
        ratings: &ratings,
        targets: &targets,
        best: best_pass_target(&targets),
    };
    let canvas = heatmap::draw(&scene, Score::SRgoal, 40.0).unwrap();
    let pixel = |p: DVec2| {
        let (x, y) = canvas.to_px(p);
        let c = canvas
            .pixmap()
            .pixel(x as u32, y as u32)
            .unwrap()
            .demultiply();
        (c.red(), c.green())
    };
    // between ball and goal the redirect angle is 180 deg: s_rgoal = 0, red
    let bad = DVec2::new(2.05, 0.05);
    assert_eq!(rater.rate(bad).s_rgoal, 0.0);
    let (r, g) = pixel(bad);
    assert!(r > 200 && g < 40, "({r}, {g})");
    // the best cell away from the drawn robots, ball, markers and title is drawn green
    let mut marks = vec![s.origin, s.ours[0].pos, s.opponents[0].pos];
    marks.extend(targets.iter().map(|t| t.pos));
    let (i, best) = ratings
        .iter()
        .enumerate()
        .filter(|(i, _)| {
            let p = grid.center_of(*i);
            let f = s.field_geometry();
            let off_lines = p.x.abs() > 0.15
                && (p.length() - f.center_circle_radius).abs() > 0.15
                && !f.opponent_defense_area().grown(0.15).contains(p)
                && f.playing_area().grown(-0.15).contains(p);
            off_lines && p.y < 2.0 && marks.iter().all(|m| (*m - p).length() > 0.5)
        })
        .max_by(|a, b| a.1.s_rgoal.total_cmp(&b.1.s_rgoal))
        .unwrap();
    // drawn with the shared scale at 1 - value (0 green), so better than 0.5 is greener
    // than red
    assert!(best.s_rgoal > 0.5);
    let want = sslplan_draw::color_scale(1.0 - best.s_rgoal);
    let (r, g) = pixel(grid.center_of(i));
    assert!(
        (i32::from(r) - i32::from(want.r)).abs() <= 2,
        "({r}, {g}) vs {want:?}"
    );
    assert!(
        (i32::from(g) - i32::from(want.g)).abs() <= 2,
        "({r}, {g}) vs {want:?}"
    );
    assert!(g > 200 && r < 255, "({r}, {g})");

    // a grid and ratings that do not match are an error, not a panic
    let short = HeatmapScene {
        ratings: &ratings[..10],
        ..scene
    };
    assert!(heatmap::draw(&short, Score::SPass, 40.0).is_err());

    let mut csv = Vec::new();
    heatmap::write_csv(&mut csv, &grid, &ratings).unwrap();
    let csv = String::from_utf8(csv).unwrap();
    let line: Vec<f64> = csv
        .lines()
        .nth(1 + i)
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert!((line[7] - best.s_rgoal).abs() < 1e-4);
    assert!((line[0] - grid.center_of(i).x).abs() < 1e-3);
}

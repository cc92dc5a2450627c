//! Heatmap pictures: colours follow the values (green the map's best, red its worst), the
//! legend's promises hold in the PNG read back, the CSV holds the values.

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
    // drawn on the map's own range: the best value of the map green, the worst red
    assert!(best.s_rgoal > 0.5);
    let all: Vec<f64> = ratings.iter().map(|r| r.s_rgoal).collect();
    let hi = all.iter().copied().fold(f64::MIN, f64::max);
    let lo = all.iter().copied().fold(f64::MAX, f64::min);
    let want = sslplan_draw::color_scale((hi - best.s_rgoal) / (hi - lo));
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

fn attack() -> Situation {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/situations/attack.json"
    ))
    .unwrap();
    serde_json::from_str(&text).unwrap()
}

/// The PNG of a map, decoded again, and a pixel reader at field points.
fn png_pixels(canvas: &sslplan_draw::Canvas) -> impl Fn(DVec2) -> (u8, u8, u8) + '_ {
    let png = canvas.encode_png().unwrap();
    let back = tiny_skia::Pixmap::decode_png(&png).unwrap();
    move |p: DVec2| {
        let (x, y) = canvas.to_px(p);
        let c = back.pixel(x as u32, y as u32).unwrap().demultiply();
        (c.red(), c.green(), c.blue())
    }
}

/// The legend's promise, checked in the PNG: every map's best cell is drawn in the colour
/// scale's top colour (green) and its worst cell in the bottom colour (red), also for
/// `s_rgoal` of the attack situation, whose best value is far below 1. Our robots are drawn
/// blue and opponents yellow, as the legend says.
#[test]
fn best_and_worst_cells_are_drawn_in_the_end_colours_of_the_scale() {
    let s = attack();
    let rater = Rater::new(&s).unwrap();
    let grid = Grid::over(&s.field_geometry(), 0.05).unwrap();
    let ratings = grid.rate(&rater);
    let scene = HeatmapScene {
        situation: &s,
        grid: &grid,
        ratings: &ratings,
        targets: &[],
        best: None,
    };
    let top = sslplan_draw::color_scale(0.0);
    let bottom = sslplan_draw::color_scale(1.0);
    let robots: Vec<DVec2> = s
        .ours
        .iter()
        .map(|r| r.pos)
        .chain(s.opponents.iter().map(|o| o.pos))
        .chain([s.origin])
        .collect();
    let f = s.field_geometry();
    // A cell whose centre no robot, ball or field line covers.
    let uncovered = |p: DVec2| {
        robots.iter().all(|r| (*r - p).length() > 0.12)
            && p.x.abs() > 0.06
            && (p.length() - f.center_circle_radius).abs() > 0.06
            && f.playing_area().grown(-0.06).contains(p)
            && [f.own_defense_area(), f.opponent_defense_area()]
                .iter()
                .all(|da| !da.grown(0.06).contains(p) || da.grown(-0.06).contains(p))
    };
    let mut tops = 0;
    for score in [Score::SRgoal, Score::SPass, Score::PGoal, Score::PPass] {
        let values: Vec<f64> = ratings.iter().map(|r| score.of(r)).collect();
        let hi = values.iter().copied().fold(f64::MIN, f64::max);
        let lo = values.iter().copied().fold(f64::MAX, f64::min);
        assert!(hi > lo, "{score:?} is flat");
        let canvas = heatmap::draw(&scene, score, 60.0).unwrap();
        let pixel = png_pixels(&canvas);
        let cells_of = |v: f64| {
            (0..grid.len())
                .filter(|&i| values[i] == v)
                .map(|i| grid.center_of(i))
                .filter(|p| uncovered(*p))
                .collect::<Vec<_>>()
        };
        // The best cell no marker covers: drawn at its place on the map's range, which is
        // the top colour itself when it is the map's best.
        let (ib, vb) = (0..grid.len())
            .filter(|&i| uncovered(grid.center_of(i)))
            .map(|i| (i, values[i]))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        let want = sslplan_draw::color_scale((hi - vb) / (hi - lo));
        let got = pixel(grid.center_of(ib));
        let near = |a: u8, b: u8| (i32::from(a) - i32::from(b)).abs() <= 1;
        assert!(
            near(got.0, want.r) && near(got.1, want.g) && near(got.2, want.b),
            "{score:?}: best uncovered {vb} of [{lo}, {hi}] drawn {got:?}, want {want:?}"
        );
        if vb == hi {
            tops += 1;
            assert_eq!(got, (top.r, top.g, top.b), "{score:?}");
        }
        for p in cells_of(lo).into_iter().take(50) {
            let want = (bottom.r, bottom.g, bottom.b);
            assert_eq!(pixel(p), want, "{score:?} worst {lo} at {p}");
        }
        let ours = sslplan_draw::colors::OURS;
        let theirs = sslplan_draw::colors::OPPONENTS;
        // A robot's disc next to its centre (the centre holds the id).
        let beside = DVec2::new(0.0, 0.06);
        assert_eq!(pixel(s.ours[1].pos + beside), (ours.r, ours.g, ours.b));
        assert_eq!(
            pixel(s.opponents[0].pos + beside),
            (theirs.r, theirs.g, theirs.b)
        );
    }
    assert!(tops >= 1, "no map with its best cell uncovered");
    let (lo, hi) = heatmap::value_range(&ratings, Score::SRgoal);
    assert!(hi < 0.5 && lo >= 0.0, "attack's s_rgoal range [{lo}, {hi}]");
}

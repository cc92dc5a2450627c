//! What the figures promise, checked on the planner's real output and on the PNG read back.

use super::wall::{crossing_y, wall_caption};
use super::*;

fn decode(path: &Path) -> tiny_skia::Pixmap {
    tiny_skia::Pixmap::decode_png(&std::fs::read(path).unwrap()).unwrap()
}

fn rgb(p: &tiny_skia::Pixmap, (x, y): (f32, f32)) -> (u8, u8, u8) {
    let c = p.pixel(x as u32, y as u32).unwrap().demultiply();
    (c.red(), c.green(), c.blue())
}

fn scratch(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sslplan-fig-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Figure 3: the selected intermediate destination lies on a drawn trajectory (the
/// selected plan's first part, drawn dashed, ends there), the destination is in the frame,
/// and the PNG shows the selected marker in magenta there.
#[test]
fn figure3_selected_destination_is_on_a_drawn_trajectory_and_dest_in_frame() {
    let config = SimConfig::default();
    let (sim, res, cands, set) = open_field_call(0, config).expect("a searching call");
    let idest = res
        .intermediate_destination
        .expect("a searching call has one");
    let (driven, towards) = selected_paths(&res);
    let nearest = driven
        .iter()
        .chain(&towards)
        .map(|p| (*p - idest).length())
        .fold(f64::INFINITY, f64::min);
    assert!(nearest < 0.01, "{nearest} m from the nearest drawn point");
    assert!((driven[0] - res.start_pos).length() < 1e-9);
    let view = figure3_view(res.start_pos, res.dest, &config.team.planner);
    assert!(view.grown(-0.3).contains(res.dest), "{view:?} {}", res.dest);
    assert!(view.contains(idest) && view.contains(res.start_pos));

    let d = scratch("fig3");
    let f = d.join("fig3.png");
    let limits = scenario::DEFAULT_LIMITS;
    figure3(&f, &sim, &res, &cands, &set, limits, &config.team.planner).unwrap();
    let png = decode(&f);
    let px = 1000.0 / view.size().max_element();
    let canvas = Canvas::new(view, px.min(110.0), 240).unwrap();
    assert_eq!(
        (png.width(), png.height()),
        (canvas.width(), canvas.height())
    );
    let m = colors::MAGENTA;
    assert_eq!(rgb(&png, canvas.to_px(idest)), (m.r, m.g, m.b));
}

/// Figure 5's caption says how the drawn path passed the wall: below its lower end for
/// the path our planner drives, and each other way for paths made up here.
#[test]
fn figure5_caption_matches_the_drawn_path() {
    let s = scenario::wall();
    let run = Sim::new(&s, SimConfig::default(), 0).run(|_| {});
    let path = &run.paths[0];
    let x = sslplan_world::constellation::WALL_X;
    let lowest = sslplan_world::constellation::WALL_Y0;
    let caption = wall_caption(&s, path);
    match crossing_y(path, x) {
        None => {
            // The drawn path, read independently: it stays on the start's side of the wall.
            assert!(path.iter().all(|p| p.x < x), "a path that crosses x = {x}");
            assert!(caption.contains("does not pass"), "{caption}");
        }
        Some(y) => {
            // The point of the drawn path nearest to the wall's line.
            let near = path
                .iter()
                .min_by(|a, b| (a.x - x).abs().total_cmp(&(b.x - x).abs()))
                .unwrap();
            assert!((near.y - y).abs() < 0.1, "{near} vs crossing at {y}");
            if near.y < lowest {
                assert!(caption.contains("below the wall's lower end"), "{caption}");
            } else {
                assert!(!caption.contains("below"), "{caption}");
            }
        }
    }
    assert!(!caption.contains("the only gap"), "{caption}");

    let line = |y0: f64, y1: f64| [DVec2::new(x - 1.0, y0), DVec2::new(x + 1.0, y1)];
    assert!(wall_caption(&s, &line(-4.6, -4.6)).contains("below the wall's lower end"));
    assert!(wall_caption(&s, &line(4.0, 3.8)).contains("gap above the wall"));
    assert!(wall_caption(&s, &line(0.0, 0.0)).contains("through the wall at y = 0.00"));
    assert!(wall_caption(&s, &[DVec2::new(-4.0, 0.0)]).contains("does not pass"));
    // Interpolated: from (-4, -1) to (-2, 1) the line crosses x = -3 at y = 0.
    let y = crossing_y(&[DVec2::new(-4.0, -1.0), DVec2::new(-2.0, 1.0)], -3.0).unwrap();
    assert!(y.abs() < 1e-12);
}

/// Figure 5 read back: our robots of the wall are drawn blue and the opponents yellow, as
/// the legend says, and the top of the view is field (no title box over it).
#[test]
fn figure5_team_colours_as_the_legend_says() {
    let s = scenario::wall();
    let run = Sim::new(&s, SimConfig::default(), 0).run(|_| {});
    let d = scratch("fig5");
    let f = d.join("fig5.png");
    wall::figure5(&f, &run, SimConfig::default()).unwrap();
    let png = decode(&f);
    let canvas = Canvas::new(half_view(), PX_PER_M, 190).unwrap();
    let beside = DVec2::new(0.0, 0.06);
    for r in s.robots.iter().filter(|r| !r.is_planned()) {
        let want = team_color(r.side);
        assert_eq!(
            rgb(&png, canvas.to_px(r.start + beside)),
            (want.r, want.g, want.b),
            "{:?} robot {}",
            r.side,
            r.id
        );
    }
    assert_eq!(team_color(Side::Own), colors::BLUE);
    assert_eq!(team_color(Side::Opponent), colors::YELLOW);
    // The top-left corner of the view is carpet, not a title box.
    let carpet = colors::CARPET;
    assert_eq!(rgb(&png, (2.0, 2.0)), (carpet.r, carpet.g, carpet.b));
}

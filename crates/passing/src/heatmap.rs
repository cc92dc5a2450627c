//! Heatmap pictures of every score and probability over the field (like the paper's figures
//! 6 and 7: red bad, green good, ball and robots drawn), and the raw values as CSV.

use std::io::Write;
use std::path::{Path, PathBuf};

use sslplan_draw::{color_scale, colors, with_alpha, Canvas, DrawError, Legend, Symbol};
use sslplan_world::{DVec2, Rect};

use crate::grid::{Grid, Score};
use crate::rating::{Rating, Strategy};
use crate::situation::Situation;
use crate::targets::PassTarget;

/// Default picture scale (px per m): the Division A field is 756 px wide.
pub const DEFAULT_PX_PER_M: f64 = 60.0;

/// Everything a heatmap shows.
#[derive(Debug, Clone, Copy)]
pub struct HeatmapScene<'a> {
    /// The situation (field, ball, robots).
    pub situation: &'a Situation,
    /// The grid the values were rated on.
    pub grid: &'a Grid,
    /// One rating per grid cell (index `iy * nx + ix`).
    pub ratings: &'a [Rating],
    /// The receivers' best pass targets.
    pub targets: &'a [PassTarget],
    /// `T_best` by equation (8), if any.
    pub best: Option<(PassTarget, Strategy)>,
}

/// Errors writing heatmaps.
#[derive(Debug, thiserror::Error)]
pub enum HeatmapError {
    /// Drawing or PNG encoding failed.
    #[error(transparent)]
    Draw(#[from] DrawError),
    /// Writing a file failed.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// The ratings do not fit the grid.
    #[error("{got} ratings for a grid of {want} cells")]
    Size {
        /// Ratings given.
        got: usize,
        /// Cells of the grid.
        want: usize,
    },
}

/// File name of the heatmap of `score`, for example `heatmap_s_rgoal.png`.
pub fn file_name(score: Score) -> String {
    format!("heatmap_{}.png", score.key())
}

/// File name of the raw values.
pub const VALUES_FILE: &str = "heatmap_values.csv";

/// The smallest and largest value of `score` over `ratings` (NaN ignored); `(0, 0)` when
/// there are none.
pub fn value_range(ratings: &[Rating], score: Score) -> (f64, f64) {
    let (lo, hi) = ratings
        .iter()
        .map(|r| score.of(r))
        .filter(|v| !v.is_nan())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo <= hi {
        (lo, hi)
    } else {
        (0.0, 0.0)
    }
}

/// Where `v` lies on the colour scale of a map whose values span `[lo, hi]`: 0 (green, the
/// top colour) for the best value `hi`, 1 (red) for the worst `lo`; a map of one value is
/// all green.
fn scale_position(v: f64, lo: f64, hi: f64) -> f64 {
    if hi - lo > 1e-12 {
        (hi - v) / (hi - lo)
    } else {
        0.0
    }
}

/// Draws the heatmap of one score: cells coloured over the map's own range of values,
/// green for its best value to red for its worst (the range is in the legend, so a map
/// whose best value is 0.155 still shows where the best places are), field lines, robots
/// (the team colours of every sslplan picture: ours blue with ids, opponents yellow), the
/// ball (pass origin), the receivers' best targets (white rings) and `T_best` (magenta
/// cross), a title and a legend.
pub fn draw(scene: &HeatmapScene<'_>, score: Score, px_per_m: f64) -> Result<Canvas, HeatmapError> {
    let grid = scene.grid;
    if scene.ratings.len() != grid.len() {
        return Err(HeatmapError::Size {
            got: scene.ratings.len(),
            want: grid.len(),
        });
    }
    let field = scene.situation.field_geometry();
    let mut c = Canvas::for_field(&field, px_per_m, 110)?;
    c.field(&field);
    let half = DVec2::splat(grid.cell / 2.0);
    let (lo, hi) = value_range(scene.ratings, score);
    for (i, r) in scene.ratings.iter().enumerate() {
        let p = grid.center_of(i);
        let v = score.of(r);
        c.fill_rect(
            Rect {
                min: p - half,
                max: p + half,
            },
            color_scale(scale_position(v, lo, hi)),
        );
    }
    field_lines(&mut c, scene);
    for o in &scene.situation.opponents {
        c.robot(o.pos, None, colors::OPPONENTS);
    }
    for r in &scene.situation.ours {
        c.robot(r.pos, Some(r.id), colors::OURS);
    }
    for t in scene.targets {
        c.ring(t.pos, 0.12, colors::WHITE, 2.0);
    }
    if let Some((b, _)) = scene.best {
        c.cross(b.pos, 14.0, colors::MAGENTA, 3.0);
    }
    c.ball(scene.situation.origin);
    c.title(score.title());
    let mut legend = Legend::new();
    legend
        .add(Symbol::Robot(colors::OURS), colors::OURS_LABEL)
        .add(Symbol::Robot(colors::OPPONENTS), colors::OPPONENTS_LABEL)
        .add(Symbol::Dot(colors::BALL), "ball = pass origin")
        .add(Symbol::Ring(colors::WHITE), "best target per robot");
    let best_label = match scene.best {
        Some((b, s)) => format!(
            "T_best: robot {} ({})",
            b.robot_id,
            match s {
                Strategy::RedirectGoal => "redirect goal",
                Strategy::Pass => "pass",
            }
        ),
        None => "T_best: none".to_string(),
    };
    legend.add(Symbol::Cross(colors::MAGENTA), best_label);
    c.legend(&legend);
    c.color_bar(
        &format!("{hi:.3} best"),
        &format!("{lo:.3} worst"),
        &format!("{}, scaled to this map's range", score.key()),
    );
    Ok(c)
}

fn field_lines(c: &mut Canvas, scene: &HeatmapScene<'_>) {
    let field = scene.situation.field_geometry();
    let line = with_alpha(colors::WHITE, 0.7);
    let play = field.playing_area();
    c.stroke_rect(play, line, 1.5);
    c.line(
        DVec2::new(0.0, play.min.y),
        DVec2::new(0.0, play.max.y),
        line,
        1.5,
    );
    c.ring(DVec2::ZERO, field.center_circle_radius, line, 1.5);
    for da in [field.own_defense_area(), field.opponent_defense_area()] {
        let r = Rect::from_corners(
            DVec2::new(da.min.x.max(play.min.x), da.min.y),
            DVec2::new(da.max.x.min(play.max.x), da.max.y),
        );
        c.stroke_rect(r, line, 1.5);
    }
}

/// Writes one PNG per score and probability ([`file_name`]) and the raw values
/// ([`VALUES_FILE`]: `x,y` in m then the seven values per cell) into `dir`, creating it.
/// Returns the files written.
pub fn write_all(
    scene: &HeatmapScene<'_>,
    dir: &Path,
    px_per_m: f64,
) -> Result<Vec<PathBuf>, HeatmapError> {
    let io = |path: &Path| {
        let path = path.display().to_string();
        move |source| HeatmapError::Io { path, source }
    };
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let mut written = Vec::new();
    for score in Score::ALL {
        let path = dir.join(file_name(score));
        draw(scene, score, px_per_m)?.save_png(&path)?;
        written.push(path);
    }
    let path = dir.join(VALUES_FILE);
    let file = std::fs::File::create(&path).map_err(io(&path))?;
    let mut w = std::io::BufWriter::new(file);
    write_csv(&mut w, scene.grid, scene.ratings).map_err(io(&path))?;
    w.flush().map_err(io(&path))?;
    written.push(path);
    Ok(written)
}

/// Writes the grid's ratings as CSV: a header, then one line per cell in index order.
pub fn write_csv(w: &mut impl Write, grid: &Grid, ratings: &[Rating]) -> std::io::Result<()> {
    write!(w, "x,y")?;
    for s in Score::ALL {
        write!(w, ",{}", s.key())?;
    }
    writeln!(w)?;
    for (i, r) in ratings.iter().enumerate().take(grid.len()) {
        let p = grid.center_of(i);
        write!(w, "{:.3},{:.3}", p.x, p.y)?;
        for s in Score::ALL {
            write!(w, ",{:.4}", s.of(r))?;
        }
        writeln!(w)?;
    }
    Ok(())
}

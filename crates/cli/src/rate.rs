//! `sslplan rate`: rate pass targets of a situation (design paper, section 3), write the
//! ratings as JSON and the heatmaps as PNG.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use serde::Serialize;
use sslplan_passing::grid::DEFAULT_CELL;
use sslplan_passing::heatmap::{self, HeatmapScene, DEFAULT_PX_PER_M};
use sslplan_passing::{
    best_pass_target, pass_targets, Grid, Rater, Rating, RobotId, Situation, Strategy,
};
use sslplan_sim::file::json_message;
use sslplan_world::DVec2;

use crate::output::{self, JsonOut};

/// Arguments of `sslplan rate`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Situation JSON: field, origin (ball), our robots, opponents, optional params (m, m/s).
    #[arg(long, value_name = "FILE")]
    pub situation: PathBuf,
    /// JSON list of points `[[x,y],...]` (m) to rate; without it the grid's cells are rated.
    #[arg(long, value_name = "FILE")]
    pub targets: Option<PathBuf>,
    /// Grid cell size (m) for the grid and the heatmaps.
    #[arg(long, value_name = "CELL", default_value_t = DEFAULT_CELL)]
    pub grid: f64,
    /// Write the ratings and the best pass target as JSON to PATH (`-` for stdout).
    #[arg(long, value_name = "PATH")]
    pub json: Option<PathBuf>,
    /// Write one heatmap PNG per score and probability, plus the raw values, into DIR.
    #[arg(long, value_name = "DIR")]
    pub heatmap: Option<PathBuf>,
}

/// One rated point of the `--json` output.
#[derive(Serialize)]
struct Point {
    pos: [f64; 2],
    #[serde(flatten)]
    rating: Rating,
}

/// The best pass target of the `--json` output.
#[derive(Serialize)]
struct Best {
    pos: [f64; 2],
    robot_id: RobotId,
    strategy: Strategy,
}

#[derive(Serialize)]
struct Output {
    points: Vec<Point>,
    best: Option<Best>,
}

/// Reads and parses a JSON file; errors name the file, line and column.
fn read_json<T: serde::de::DeserializeOwned>(path: &Path, what: &str) -> Result<T> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read {what} file {}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| {
        anyhow::anyhow!(
            "{}:{}:{}: invalid {what}: {}",
            path.display(),
            e.line(),
            e.column(),
            json_message(&e)
        )
    })
}

pub fn run(args: Args) -> Result<()> {
    let situation: Situation = read_json(&args.situation, "situation")?;
    situation
        .validate()
        .map_err(|e| anyhow::anyhow!("{}: invalid situation: {e}", args.situation.display()))?;
    let targets: Option<Vec<DVec2>> = match &args.targets {
        Some(path) => {
            let list: Vec<[f64; 2]> = read_json(path, "targets")?;
            let list: Vec<DVec2> = list.into_iter().map(DVec2::from).collect();
            situation
                .validate_targets(&list)
                .map_err(|e| anyhow::anyhow!("{}: invalid targets: {e}", path.display()))?;
            Some(list)
        }
        None => None,
    };
    let field = situation.field_geometry();
    let grid = Grid::over(&field, args.grid).map_err(|e| anyhow::anyhow!("--grid: {e}"))?;
    let rater = Rater::new(&situation)
        .map_err(|e| anyhow::anyhow!("{}: invalid situation: {e}", args.situation.display()))?;
    // Outputs are checked (and created) before anything is rated.
    let json_out = match &args.json {
        Some(p) => Some(JsonOut::create(p, "--json file")?),
        None => None,
    };
    let heatmap_dir = match &args.heatmap {
        Some(d) => Some(output::create_dir(d, "--heatmap")?),
        None => None,
    };

    let receivers = pass_targets(&rater, &situation.ours);
    let best = best_pass_target(&receivers);

    let need_grid = targets.is_none() || args.heatmap.is_some();
    let grid_ratings = if need_grid {
        grid.rate(&rater)
    } else {
        Vec::new()
    };

    match best {
        Some((t, s)) => output::note!(
            "best pass target: robot {} at [{:.2}, {:.2}] m, {} (s_rgoal {:.3}, s_pass {:.3})",
            t.robot_id,
            t.pos.x,
            t.pos.y,
            match s {
                Strategy::RedirectGoal => "redirect goal",
                Strategy::Pass => "pass",
            },
            t.rating.s_rgoal,
            t.rating.s_pass
        ),
        None => output::note!("best pass target: none (no receiver besides the passer)"),
    }

    if let Some(json_out) = json_out {
        let points: Vec<Point> = match &targets {
            Some(list) => list
                .iter()
                .map(|&p| Point {
                    pos: p.to_array(),
                    rating: rater.rate(p),
                })
                .collect(),
            None => grid_ratings
                .iter()
                .enumerate()
                .map(|(i, &rating)| {
                    let p = grid.center_of(i);
                    Point {
                        pos: [p.x, p.y],
                        rating,
                    }
                })
                .collect(),
        };
        let out = Output {
            points,
            best: best.map(|(t, strategy)| Best {
                pos: [t.pos.x, t.pos.y],
                robot_id: t.robot_id,
                strategy,
            }),
        };
        let text = serde_json::to_string(&out)?;
        let file = match &json_out {
            JsonOut::File(f) => Some(f.path().display().to_string()),
            JsonOut::Stdout => None,
        };
        json_out.write(&text)?;
        if let Some(f) = file {
            output::note!("wrote {f} ({} points)", out.points.len());
        }
    }

    if let Some(dir) = &heatmap_dir {
        let scene = HeatmapScene {
            situation: &situation,
            grid: &grid,
            ratings: &grid_ratings,
            targets: &receivers,
            best,
        };
        let files = heatmap::write_all(&scene, dir, DEFAULT_PX_PER_M)?;
        for f in files {
            output::note!("wrote {}", f.display());
        }
    }
    Ok(())
}

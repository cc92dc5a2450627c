//! Renders the README's heatmaps from `examples/situations/` into `docs/img/`:
//! `cargo run -p sslplan-passing --example docs_heatmaps` (from the repository root).

use std::path::Path;

use sslplan_passing::heatmap::{self, HeatmapScene};
use sslplan_passing::{best_pass_target, pass_targets, Grid, Rater, Score, Situation};

fn render(situation: &str, score: Score, out: &str) -> Result<(), Box<dyn std::error::Error>> {
    let text = std::fs::read_to_string(situation)?;
    let situation: Situation = serde_json::from_str(&text)?;
    let rater = Rater::new(&situation)?;
    let grid = Grid::over(&situation.field_geometry(), 0.05)?;
    let ratings = grid.rate(&rater);
    let targets = pass_targets(&rater, &situation.ours);
    let scene = HeatmapScene {
        situation: &situation,
        grid: &grid,
        ratings: &ratings,
        targets: &targets,
        best: best_pass_target(&targets),
    };
    heatmap::draw(&scene, score, 40.0)?.save_png(Path::new(out))?;
    println!("wrote {out}");
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    std::fs::create_dir_all("docs/img")?;
    let corridor = "examples/situations/attack.json";
    let reach = "examples/situations/attack_reach_time.json";
    render(corridor, Score::SRgoal, "docs/img/heatmap_s_rgoal.png")?;
    render(
        corridor,
        Score::PPass,
        "docs/img/heatmap_p_pass_corridor.png",
    )?;
    render(
        reach,
        Score::PPass,
        "docs/img/heatmap_p_pass_reach_time.png",
    )?;
    Ok(())
}

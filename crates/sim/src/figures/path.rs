//! The executed path of a scenario file's run (`path_<file>.png`): the whole field, the
//! robots where they started, robot 0's path coloured from start (green) to end (red), its
//! destination, and a caption with the outcome, computed from the run.

use super::{
    destination_marker, draw_world, path_legend, reach_outcome, time_coloured_path, PX_PER_M,
};
use crate::sim::{RunResult, Sim, SimConfig};
use crate::Scenario;
use glam::DVec2;
use sslplan_draw::{Canvas, DrawError};
use sslplan_world::Rect;
use std::path::Path;

/// The file name of the path figure of the scenario `name` (a file path or a name).
pub fn path_figure_file(name: &str) -> String {
    let stem = Path::new(name)
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("scenario");
    format!("path_{stem}.png")
}

/// Draws robot 0's executed path of `run` on `s` into `file`.
pub(super) fn figure_path(
    file: &Path,
    name: &str,
    s: &Scenario,
    run: &RunResult,
    config: SimConfig,
) -> Result<(), DrawError> {
    let sim = Sim::new(s, config, 0);
    let half = DVec2::new(s.field.length / 2.0 + 0.25, s.field.width / 2.0 + 0.25);
    let mut c = Canvas::new(Rect::from_corners(-half, half), PX_PER_M * 0.75, 150)?;
    draw_world(&mut c, &sim, None);
    let pts = run.paths.first().map(|p| p.as_slice()).unwrap_or(&[]);
    time_coloured_path(&mut c, pts);
    if let Some(d) = s.robots.first().and_then(|r| r.dest()) {
        destination_marker(&mut c, d);
    }
    let length: f64 = pts.windows(2).map(|w| w[0].distance(w[1])).sum();
    c.title(&format!("Executed path: {name}"));
    let outcome = reach_outcome(s, run);
    c.band_text(&format!(
        "Robot 0 {outcome}; path {length:.2} m; contacts {}; field exits {}; smallest gap \
         to another robot {:.3} m.",
        run.events.contacts,
        run.events.field_exits,
        run.min_clearance.first().copied().unwrap_or(f64::NAN)
    ));
    c.legend(&path_legend());
    c.save_png(file)
}

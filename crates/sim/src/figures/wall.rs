//! Figure 5: the wall scenario and the path robot 0 drove past it, with a caption computed
//! from the drawn path (which end of the wall it went round).

use super::{
    destination_marker, draw_world, path_legend, reach_outcome, time_coloured_path, PX_PER_M,
};
use crate::scenario;
use crate::sim::{RunResult, Sim, SimConfig};
use glam::DVec2;
use sslplan_draw::{Canvas, DrawError};
use sslplan_world::ROBOT_RADIUS;
use std::path::Path;

/// The wall of the wall scenario: its x (m) and the lowest and highest robot centre (m).
fn wall_extent(s: &crate::Scenario) -> (f64, f64, f64) {
    let x = sslplan_world::constellation::WALL_X;
    let ys = s
        .robots
        .iter()
        .filter(|r| !r.is_planned() && (r.start.x - x).abs() < 1e-9)
        .map(|r| r.start.y);
    let (lo, hi) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| {
        (lo.min(y), hi.max(y))
    });
    (x, lo, hi)
}

/// Where a path first crosses the vertical line `x = wall_x`: the y there (m), linearly
/// interpolated between the two points on either side.
pub(super) fn crossing_y(path: &[DVec2], wall_x: f64) -> Option<f64> {
    path.windows(2).find_map(|w| {
        let (a, b) = (w[0].x - wall_x, w[1].x - wall_x);
        if a == 0.0 {
            return Some(w[0].y);
        }
        (a * b < 0.0 || b == 0.0).then(|| w[0].y + (w[1].y - w[0].y) * a / (a - b))
    })
}

/// Figure 5's caption of the wall and of how the drawn path got past it.
pub(super) fn wall_caption(s: &crate::Scenario, path: &[DVec2]) -> String {
    let (x, lo, hi) = wall_extent(s);
    let top = s.field.width / 2.0;
    let n = s.robots.len() - 1;
    let wall = format!(
        "{n} robots at x = {x:.1} m from y = {lo:.2} to {hi:.2} m: a {:.2} m gap at the top \
         edge, none inside the field at the lower end.",
        (top - (hi + ROBOT_RADIUS)).max(0.0)
    );
    let passage = match crossing_y(path, x) {
        None => "The path does not pass the wall.".to_string(),
        Some(y) if y < lo => format!(
            "The path passes below the wall's lower end (y = {y:.2} m), through the run-off area."
        ),
        Some(y) if y > hi => {
            format!("The path passes through the gap above the wall (y = {y:.2} m).")
        }
        Some(y) => format!("The path passes through the wall at y = {y:.2} m."),
    };
    format!("{wall} {passage}")
}

pub(super) fn figure5(path: &Path, run: &RunResult, config: SimConfig) -> Result<(), DrawError> {
    let s = scenario::wall();
    let sim = Sim::new(&s, config, 0);
    let mut c = Canvas::new(super::half_view(), PX_PER_M, 190)?;
    draw_world(&mut c, &sim, None);
    let path_pts = run.paths.first().map(|p| p.as_slice()).unwrap_or(&[]);
    time_coloured_path(&mut c, path_pts);
    if let Some(d) = s.robots[0].dest() {
        destination_marker(&mut c, d);
    }
    c.title("Fig. 5: a wall of robots");
    let outcome = reach_outcome(&s, run);
    c.band_text(&format!(
        "Robot 0 from (-4.5, -2.0) to (-1.5, -2.0): {outcome}."
    ));
    c.band_text(&wall_caption(&s, path_pts));
    c.band_text(&format!(
        "Contacts: {}; times the robot's center left the field (crossed a field line): {}.",
        run.events.contacts, run.events.field_exits
    ));
    c.legend(&path_legend());
    c.save_png(path)
}

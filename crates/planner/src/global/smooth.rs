//! The grid path as a few waypoints (ours): greedy line-of-sight shortening ("string
//! pulling"), from each waypoint the farthest later path cell whose straight segment keeps
//! at least the clearance the grid path itself keeps between them, so a shortcut never
//! passes closer to an obstacle than the channel the path takes.

use super::grid::{Grid, CLEARANCE_CAP};
use glam::DVec2;

/// Whether the segment from `a` to `b` (m) keeps at least `min_clearance` (m) at samples
/// half a cell apart.
pub(crate) fn visible(grid: &Grid, a: DVec2, b: DVec2, min_clearance: f32) -> bool {
    let d = b - a;
    let n = ((d.length() / (0.5 * grid.cell)).ceil() as usize).max(1);
    (0..=n).all(|k| grid.clearance_at(a + d * (k as f64 / n as f64)) >= min_clearance)
}

/// Writes into `out` the waypoints after `points[0]` of the shortened path through
/// `points` (m), the last point included.
pub(crate) fn shorten(grid: &Grid, points: &[DVec2], out: &mut Vec<DVec2>) {
    out.clear();
    if points.len() < 2 {
        return;
    }
    let mut i = 0;
    while i + 1 < points.len() {
        let mut threshold = CLEARANCE_CAP
            .min(grid.clearance_at(points[i]))
            .min(grid.clearance_at(points[i + 1]));
        let mut j_best = i + 1;
        for j in i + 2..points.len() {
            threshold = threshold.min(grid.clearance_at(points[j]));
            if visible(grid, points[i], points[j], threshold - 1e-3) {
                j_best = j;
            } else {
                break;
            }
        }
        out.push(points[j_best]);
        i = j_best;
    }
}

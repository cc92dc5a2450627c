//! The pass rating layer: the passing crate rates every cell of a coarse grid for the
//! current frame, with the ball as the pass origin, our team blue and the yellow robots as
//! opponents; `T_best` is equation (8)'s pick.

use crate::frame::{point, round_to, Frame, Heatmap};
use glam::DVec2;
use sslplan_passing::grid::Grid;
use sslplan_passing::rating::{select_best, Rater, Rating};
use sslplan_passing::{RatingParams, Score};
use sslplan_world::{Field, Team};

/// Heatmaps a second at most.
pub const HEATMAP_RATE_HZ: f64 = 4.0;
/// Grid cell of the layer (m): 60 x 45 cells on the Division A field.
pub const HEATMAP_CELL: f64 = 0.2;

/// The heatmap of `score` for `frame` on `field`; `None` without a ball or when the
/// situation cannot be rated (for example more opponents than the rater takes).
pub fn heatmap_of(frame: &Frame, field: &Field, score: Score) -> Option<Heatmap> {
    let origin = frame.ball.map(|[x, y]| DVec2::new(x, y))?;
    let opponents: Vec<(DVec2, DVec2)> = frame
        .robots
        .iter()
        .filter(|r| r.team == Team::Yellow)
        .map(|r| (DVec2::from(r.pos), DVec2::from(r.vel)))
        .collect();
    let rater = Rater::from_parts(*field, origin, &opponents, RatingParams::default()).ok()?;
    let grid = Grid::over(field, HEATMAP_CELL).ok()?;
    let mut ratings = vec![Rating::default(); grid.len()];
    grid.rate_into(&rater, &mut ratings);
    let best = select_best(&ratings).map(|(i, _)| point(grid.center_of(i), 3));
    Some(Heatmap {
        index: frame.index,
        score,
        cell: grid.cell,
        nx: grid.nx,
        ny: grid.ny,
        origin: point(grid.first_center, 3),
        values: ratings.iter().map(|r| round_to(score.of(r), 2)).collect(),
        best,
    })
}

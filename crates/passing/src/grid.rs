//! Rating a whole field on a grid of cells (default 5 cm), the data behind the heatmaps.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use sslplan_world::{DVec2, Field};

use crate::error::RatingError;
use crate::rating::{Rater, Rating};

/// Default grid cell (m): 240 x 180 cells on the Division A field.
pub const DEFAULT_CELL: f64 = 0.05;

/// A regular grid of square cells covering a field's playing area, centered on the field.
/// Cell `(ix, iy)` has index `iy * nx + ix`; `ix` grows with x, `iy` with y.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Grid {
    /// Cell size (m).
    pub cell: f64,
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// Center of cell (0, 0) (m).
    pub first_center: DVec2,
}

impl Grid {
    /// The grid over `field`'s playing area with cells of `cell` metres (0.01 to 3 m); the
    /// cell count per axis is the rounded quotient, at least 1.
    pub fn over(field: &Field, cell: f64) -> Result<Grid, RatingError> {
        if !(cell.is_finite() && (0.01..=3.0).contains(&cell)) {
            return Err(RatingError::Cell(cell));
        }
        let nx = ((field.length / cell).round() as usize).max(1);
        let ny = ((field.width / cell).round() as usize).max(1);
        let first_center = DVec2::new(
            -(nx as f64) * cell / 2.0 + cell / 2.0,
            -(ny as f64) * cell / 2.0 + cell / 2.0,
        );
        Ok(Grid {
            cell,
            nx,
            ny,
            first_center,
        })
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.nx * self.ny
    }

    /// Whether the grid has no cells.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Center of cell `(ix, iy)` (m).
    #[inline]
    pub fn center(&self, ix: usize, iy: usize) -> DVec2 {
        self.first_center + DVec2::new(ix as f64, iy as f64) * self.cell
    }

    /// Center of the cell with index `i` (m).
    pub fn center_of(&self, i: usize) -> DVec2 {
        self.center(i % self.nx.max(1), i / self.nx.max(1))
    }

    /// Rates every cell center into `out` (row by row, index `iy * nx + ix`) on this thread.
    /// Only the first `min(out.len(), len())` cells are written. Allocates nothing.
    pub fn rate_into(&self, rater: &Rater, out: &mut [Rating]) {
        for (row, chunk) in out.chunks_mut(self.nx.max(1)).take(self.ny).enumerate() {
            self.rate_row(rater, row, chunk);
        }
    }

    /// As [`Grid::rate_into`], rows spread over the rayon thread pool.
    pub fn rate_into_par(&self, rater: &Rater, out: &mut [Rating]) {
        out.par_chunks_mut(self.nx.max(1))
            .take(self.ny)
            .enumerate()
            .for_each(|(row, chunk)| self.rate_row(rater, row, chunk));
    }

    /// Rates every cell (in parallel) into a new vector.
    pub fn rate(&self, rater: &Rater) -> Vec<Rating> {
        let mut out = vec![Rating::default(); self.len()];
        self.rate_into_par(rater, &mut out);
        out
    }

    #[inline]
    fn rate_row(&self, rater: &Rater, row: usize, chunk: &mut [Rating]) {
        for (ix, cell) in chunk.iter_mut().enumerate() {
            *cell = rater.rate(self.center(ix, row));
        }
    }
}

/// The seven values of a [`Rating`], for heatmaps and tables.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Score {
    /// [`Rating::p_angle`].
    PAngle,
    /// [`Rating::p_dist_goal`].
    PDistGoal,
    /// [`Rating::p_dist_pass`].
    PDistPass,
    /// [`Rating::p_pass`].
    PPass,
    /// [`Rating::p_goal`].
    PGoal,
    /// [`Rating::s_rgoal`].
    SRgoal,
    /// [`Rating::s_pass`].
    SPass,
}

impl Score {
    /// All scores, probabilities first.
    pub const ALL: [Score; 7] = [
        Score::PAngle,
        Score::PDistGoal,
        Score::PDistPass,
        Score::PPass,
        Score::PGoal,
        Score::SRgoal,
        Score::SPass,
    ];

    /// The JSON key, for example `"s_rgoal"`.
    pub fn key(self) -> &'static str {
        match self {
            Score::PAngle => "p_angle",
            Score::PDistGoal => "p_dist_goal",
            Score::PDistPass => "p_dist_pass",
            Score::PPass => "p_pass",
            Score::PGoal => "p_goal",
            Score::SRgoal => "s_rgoal",
            Score::SPass => "s_pass",
        }
    }

    /// A one-line description for legends.
    pub fn title(self) -> &'static str {
        match self {
            Score::PAngle => "p_angle: redirect angle",
            Score::PDistGoal => "p_dist: pass + shot distance",
            Score::PDistPass => "p_dist: pass distance",
            Score::PPass => "p_pass: pass not intercepted",
            Score::PGoal => "p_goal: free goal angle",
            Score::SRgoal => "s_rgoal: redirect goal score",
            Score::SPass => "s_pass: pass score",
        }
    }

    /// This score's value in a rating.
    #[inline]
    pub fn of(self, r: &Rating) -> f64 {
        match self {
            Score::PAngle => r.p_angle,
            Score::PDistGoal => r.p_dist_goal,
            Score::PDistPass => r.p_dist_pass,
            Score::PPass => r.p_pass,
            Score::PGoal => r.p_goal,
            Score::SRgoal => r.s_rgoal,
            Score::SPass => r.s_pass,
        }
    }
}

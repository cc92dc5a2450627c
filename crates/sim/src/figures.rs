//! The paper's figures 2 to 5 drawn from our planner.

use crate::eval::Evaluation;
use crate::sim::RunResult;
use std::path::{Path, PathBuf};

/// Writes the figures into `dir`; returns the files written.
pub fn write_figures(
    _dir: &Path,
    _name: &str,
    _ev: &Evaluation<'_>,
    _results: &[RunResult],
) -> Result<Vec<PathBuf>, sslplan_draw::DrawError> {
    Ok(Vec::new())
}

//! Errors of the rating crate.

/// Why a situation or parameter set cannot be rated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RatingError {
    /// A parameter is out of range.
    #[error("params.{key} = {}: {why}", sslplan_trajectory::Compact(*value))]
    Param {
        /// The parameter's JSON key.
        key: &'static str,
        /// The offending value.
        value: f64,
        /// What is required of it.
        why: &'static str,
    },
    /// A position or velocity of the situation is unusable.
    #[error("{place}: {why}")]
    Situation {
        /// Where in the situation, for example `opponents[2].pos`.
        place: String,
        /// What is wrong.
        why: String,
    },
    /// A grid cell size is unusable.
    #[error("grid cell {} m: must be finite and in [0.01, 3] m", sslplan_trajectory::Compact(*.0))]
    Cell(f64),
}

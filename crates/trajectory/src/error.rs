use core::fmt;

/// Why a trajectory could not be generated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TrajError {
    /// An input value is NaN or infinite.
    NonFinite {
        /// Which input (for example `"s0.x"`).
        name: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A limit is not finite and strictly positive.
    InvalidLimit {
        /// `"vmax"` or `"amax"`.
        name: &'static str,
        /// The offending value.
        value: f64,
    },
}

impl fmt::Display for TrajError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TrajError::NonFinite { name, value } => {
                write!(f, "{name} must be a finite number, got {value}")
            }
            TrajError::InvalidLimit { name, value } => {
                write!(f, "{name} must be finite and greater than 0, got {value}")
            }
        }
    }
}

impl core::error::Error for TrajError {}

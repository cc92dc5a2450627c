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
    /// A position or velocity is finite but beyond [`crate::MAX_MAGNITUDE`] in magnitude.
    OutOfRange {
        /// Which input (for example `"v0.y"`).
        name: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A limit is not finite and within [[`crate::MIN_LIMIT`], [`crate::MAX_LIMIT`]].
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
                write!(
                    f,
                    "{name} must be a finite number, got {}",
                    crate::Compact(*value)
                )
            }
            TrajError::OutOfRange { name, value } => write!(
                f,
                "{name} must be at most {:e} in magnitude, got {}",
                crate::MAX_MAGNITUDE,
                crate::Compact(*value)
            ),
            TrajError::InvalidLimit { name, value } => write!(
                f,
                "{name} must be greater than 0 (between {:e} and {:e}), got {}",
                crate::MIN_LIMIT,
                crate::MAX_LIMIT,
                crate::Compact(*value)
            ),
        }
    }
}

impl core::error::Error for TrajError {}

//! Numbers in messages: [`Compact`] prints a float the way a person writes it, so an absurd
//! input such as `1e308` appears as `1e308` in an error, not as a 309-digit decimal.

use core::fmt;

/// Displays an `f64` compactly: plain decimal (shortest round-trip form) for magnitudes in
/// `[1e-4, 1e9)` and zero, scientific notation (shortest round-trip mantissa) otherwise;
/// NaN and infinities as `NaN`, `inf`, `-inf`.
///
/// ```
/// use sslplan_trajectory::Compact;
/// assert_eq!(Compact(1e308).to_string(), "1e308");
/// assert_eq!(Compact(-2.5e-9).to_string(), "-2.5e-9");
/// assert_eq!(Compact(3.25).to_string(), "3.25");
/// assert_eq!(Compact(f64::INFINITY).to_string(), "inf");
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Compact(pub f64);

impl fmt::Display for Compact {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        let magnitude = v.abs();
        if v.is_finite() && v != 0.0 && !(1e-4..1e9).contains(&magnitude) {
            write!(f, "{v:e}")
        } else {
            write!(f, "{v}")
        }
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::Compact;
    use std::string::ToString;

    /// Parsing the printed text gives the number back, and the text stays short, for
    /// numbers of every magnitude.
    #[test]
    fn round_trips_and_stays_short() {
        let mut x = 1.0e-300_f64;
        while x < 1.0e300 {
            for v in [x, -x, x * 1.2345678901234567] {
                let s = Compact(v).to_string();
                let back: f64 = s.parse().unwrap();
                assert_eq!(back, v, "{s}");
                assert!(s.len() <= 24, "{s} is too long for {v:e}");
            }
            x *= 7.3;
        }
        assert_eq!(Compact(0.0).to_string(), "0");
        assert_eq!(Compact(f64::NAN).to_string(), "NaN");
        assert_eq!(Compact(f64::NEG_INFINITY).to_string(), "-inf");
    }
}

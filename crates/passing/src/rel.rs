//! The ramp `rel(x, min, max)` of the design paper, equation (11).

/// Linear ramp from 0 at `min` to 1 at `max`, clamped to `[0, 1]` (equation 11).
///
/// Degenerate cases: when `max <= min` the ramp is a step (1 for `x >= max`, else 0); a NaN
/// `x` or NaN bound gives 0, so a broken input never turns into a good rating.
///
/// ```
/// use sslplan_passing::rel;
/// assert_eq!(rel(0.5, 0.0, 1.0), 0.5);
/// assert_eq!(rel(2.0, 0.0, 1.0), 1.0);
/// assert_eq!(rel(-1.0, 0.0, 1.0), 0.0);
/// ```
#[inline]
pub fn rel(x: f64, min: f64, max: f64) -> f64 {
    if x >= max {
        1.0
    } else if x > min {
        // (x - min) / (max - min), only reached for min < x < max, so max > min
        (x - min) / (max - min)
    } else {
        0.0
    }
}

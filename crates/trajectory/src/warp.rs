//! A time warp: the same path, driven slower. A trajectory `p` followed at the warped time
//! `sigma(t)` passes the same points in the same order, with velocity `p'(sigma) sigma'`
//! and acceleration `p''(sigma) sigma'^2 + p'(sigma) sigma''` (chain rule). Here the rate
//! `sigma'` falls linearly from 1 at `fall` (1/s^2) to `rate` and then stays there, so the
//! velocity never jumps; a rate of 0 stops on the path (ours, for the slow-down and the
//! emergency brake of section 2.6).

/// The warp `sigma(t)`: `sigma'(0) = 1`, `sigma'' = -fall` until `sigma' = rate`, then
/// `sigma' = rate`. `Copy`, no allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeWarp {
    rate: f64,
    fall: f64,
}

impl TimeWarp {
    /// The warp to `rate` (clamped to `[0, 1]`, NaN taken as 1) reached at `fall` (1/s^2;
    /// non-finite or <= 0 taken as an immediate change, 1e9). `None` for the identity
    /// (rate 1).
    pub fn new(rate: f64, fall: f64) -> Option<Self> {
        let rate = if rate.is_nan() {
            1.0
        } else {
            rate.clamp(0.0, 1.0)
        };
        let fall = if fall.is_finite() && fall > 0.0 {
            fall
        } else {
            1e9
        };
        (rate < 1.0).then_some(TimeWarp { rate, fall })
    }

    /// The final rate `sigma'` (0 to 1).
    pub fn rate(&self) -> f64 {
        self.rate
    }

    /// How fast the rate falls (1/s^2).
    pub fn fall(&self) -> f64 {
        self.fall
    }

    /// When the rate reaches its final value (s).
    #[inline]
    fn t_fall(&self) -> f64 {
        (1.0 - self.rate) / self.fall
    }

    /// `(sigma, sigma', sigma'')` at `t` (s; negative is 0).
    #[inline]
    pub fn at(&self, t: f64) -> (f64, f64, f64) {
        let t = t.max(0.0);
        let t1 = self.t_fall();
        if t < t1 {
            (t - 0.5 * self.fall * t * t, 1.0 - self.fall * t, -self.fall)
        } else {
            let s1 = t1 - 0.5 * self.fall * t1 * t1;
            (s1 + self.rate * (t - t1), self.rate, 0.0)
        }
    }

    /// The warped time at which `sigma` is reached (s), infinity when never (a stop before
    /// it).
    #[inline]
    pub fn time_of(&self, sigma: f64) -> f64 {
        let sigma = sigma.max(0.0);
        let t1 = self.t_fall();
        let s1 = t1 - 0.5 * self.fall * t1 * t1;
        if sigma <= s1 {
            // sigma = t - fall t^2 / 2, the smaller root.
            let d = (1.0 - 2.0 * self.fall * sigma).max(0.0);
            (1.0 - crate::sqrt(d)) / self.fall
        } else if self.rate > 0.0 {
            t1 + (sigma - s1) / self.rate
        } else {
            f64::INFINITY
        }
    }

    /// The largest `sigma` ever reached: infinity unless the rate falls to 0.
    #[inline]
    pub fn sigma_max(&self) -> f64 {
        if self.rate > 0.0 {
            f64::INFINITY
        } else {
            0.5 / self.fall
        }
    }

    /// Both warps as one of this family: the product of the rates, the faster fall. Not
    /// their exact composition, but on the same path.
    pub fn then(&self, other: &TimeWarp) -> TimeWarp {
        TimeWarp {
            rate: self.rate * other.rate,
            fall: self.fall.max(other.fall),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identity_is_none_and_bad_input_is_sanitized() {
        assert!(TimeWarp::new(1.0, 2.0).is_none());
        assert!(TimeWarp::new(f64::NAN, 2.0).is_none());
        let w = TimeWarp::new(-1.0, f64::NAN).unwrap();
        assert_eq!(w.rate(), 0.0);
        assert_eq!(w.fall(), 1e9);
    }

    #[test]
    fn sigma_is_continuous_and_time_of_inverts_it() {
        let w = TimeWarp::new(0.4, 1.5).unwrap();
        let mut prev = w.at(0.0);
        assert_eq!(prev, (0.0, 1.0, -1.5));
        for i in 1..400 {
            let t = i as f64 * 0.005;
            let now = w.at(t);
            // Integrating sigma' by the trapezoid rule gives sigma (exact: sigma' is
            // piecewise linear).
            let step = 0.5 * (prev.1 + now.1) * 0.005;
            assert!((now.0 - prev.0 - step).abs() < 1e-6, "t {t}");
            assert!((w.time_of(now.0) - t).abs() < 1e-6, "t {t}");
            prev = now;
        }
        assert_eq!(prev.1, 0.4);
    }

    #[test]
    fn a_stop_ends_at_sigma_max() {
        let w = TimeWarp::new(0.0, 2.0).unwrap();
        assert!((w.at(10.0).0 - 0.25).abs() < 1e-12);
        assert_eq!(w.sigma_max(), 0.25);
        assert_eq!(w.time_of(0.3), f64::INFINITY);
        assert!((w.time_of(0.25) - 0.5).abs() < 1e-9);
    }
}

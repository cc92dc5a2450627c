//! Bounded statistics of the live loop: a log-bucket histogram of durations whose memory is
//! fixed whatever the length of the match, with quantiles to within half a percent.
//!
//! ```
//! use sslplan_ssl::stats::Histogram;
//! let mut h = Histogram::new();
//! for k in 1..=100 {
//!     h.record(k as f64 * 1e-3); // 1 ms ... 100 ms
//! }
//! let q = h.quantiles();
//! assert_eq!(q.count, 100);
//! assert!((q.median_ms - 50.0).abs() <= 0.5);
//! assert_eq!(q.max_ms, 100.0);
//! ```

/// Median, 99th percentile and maximum (ms).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Quantiles {
    /// Number of samples.
    pub count: u64,
    /// Median (ms).
    pub median_ms: f64,
    /// 99th percentile (ms).
    pub p99_ms: f64,
    /// Maximum (ms).
    pub max_ms: f64,
}

/// Smallest resolved duration (s); shorter ones share the first bucket.
const LOW: f64 = 1e-6;
/// Ratio between bucket edges: quantiles are within `RATIO.sqrt() - 1` (0.5%) of the truth.
const RATIO: f64 = 1.01;
/// Buckets from 1 us to 100 s; longer durations share the last one.
const BUCKETS: usize = 1852;

/// A histogram of durations (s) with geometric buckets: 1% wide from 1 us to 100 s.
/// Recording is O(1) and allocation-free; the memory (about 7 KB) is allocated once.
#[derive(Debug, Clone)]
pub struct Histogram {
    counts: Box<[u32]>,
    count: u64,
    min: f64,
    max: f64,
}

impl Default for Histogram {
    fn default() -> Self {
        Self::new()
    }
}

impl Histogram {
    /// An empty histogram.
    pub fn new() -> Self {
        Histogram {
            counts: vec![0; BUCKETS].into_boxed_slice(),
            count: 0,
            min: f64::INFINITY,
            max: 0.0,
        }
    }

    fn bucket(v: f64) -> usize {
        if v <= LOW {
            return 0;
        }
        let k = ((v / LOW).ln() / RATIO.ln()).floor();
        (k as usize + 1).min(BUCKETS - 1)
    }

    /// Geometric middle of bucket `k` (s).
    fn middle(k: usize) -> f64 {
        if k == 0 {
            return 0.0;
        }
        LOW * RATIO.powf(k as f64 - 0.5)
    }

    /// Adds one duration (s). Negative and non-finite values are ignored.
    pub fn record(&mut self, seconds: f64) {
        if !(seconds.is_finite() && seconds >= 0.0) {
            return;
        }
        let k = Self::bucket(seconds);
        self.counts[k] = self.counts[k].saturating_add(1);
        self.count += 1;
        self.min = self.min.min(seconds);
        self.max = self.max.max(seconds);
    }

    /// Number of samples.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// The nearest-rank `p`-quantile (s), `p` in [0, 1]; 0 when empty. Within 0.5% of the
    /// exact value (and inside the observed range).
    pub fn quantile(&self, p: f64) -> f64 {
        if self.count == 0 {
            return 0.0;
        }
        let rank = ((p.clamp(0.0, 1.0) * self.count as f64).ceil() as u64).clamp(1, self.count);
        let mut seen = 0u64;
        for (k, &c) in self.counts.iter().enumerate() {
            seen += u64::from(c);
            if seen >= rank && k == BUCKETS - 1 {
                // The overflow bucket: beyond 100 s only the maximum is known.
                return self.max;
            }
            if seen >= rank {
                return Self::middle(k).clamp(self.min, self.max);
            }
        }
        self.max
    }

    /// Median, p99 and maximum in milliseconds.
    pub fn quantiles(&self) -> Quantiles {
        Quantiles {
            count: self.count,
            median_ms: self.quantile(0.5) * 1000.0,
            p99_ms: self.quantile(0.99) * 1000.0,
            max_ms: if self.count == 0 {
                0.0
            } else {
                self.max * 1000.0
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Nearest-rank quantile of a sorted copy: the definition, written independently.
    fn exact(samples: &[f64], p: f64) -> f64 {
        let mut v = samples.to_vec();
        v.sort_by(f64::total_cmp);
        let rank = ((p * v.len() as f64).ceil() as usize).clamp(1, v.len());
        v[rank - 1]
    }

    proptest! {
        #[test]
        fn quantiles_within_half_a_percent(
            samples in prop::collection::vec(2e-6f64..50.0, 1..400),
            p in 0.0f64..1.0,
        ) {
            let mut h = Histogram::new();
            for &s in &samples {
                h.record(s);
            }
            let want = exact(&samples, p);
            let got = h.quantile(p);
            prop_assert!((got - want).abs() <= 0.0051 * want, "p {p}: {got} vs {want}");
            prop_assert_eq!(h.quantiles().max_ms, exact(&samples, 1.0) * 1000.0);
        }
    }

    #[test]
    fn empty_bad_and_extreme_values() {
        let mut h = Histogram::new();
        assert_eq!(h.quantiles(), Quantiles::default());
        h.record(f64::NAN);
        h.record(-1.0);
        h.record(f64::INFINITY);
        assert_eq!(h.count(), 0);
        h.record(0.0);
        h.record(1e6);
        assert_eq!(h.count(), 2);
        assert_eq!(h.quantile(0.0), 0.0);
        assert_eq!(h.quantile(1.0), 1e6);
    }
}

//! The one home of the trajectory workloads and the bisection baseline: `sslplan bench
//! traj`, the criterion benches, the `gen2d` example and the property tests of
//! `sslplan-trajectory` all draw their requests and their reference from here.
//!
//! ```
//! use sslplan_traj_testkit::{bisection_2d, requests, Workload};
//! let reqs = requests(100, 2019, Workload::Field);
//! let r = &reqs[0];
//! let (x, y) = bisection_2d(r.s0, r.v0, r.s1, r.limits).unwrap();
//! assert!((x.total_time() - y.total_time()).abs() < 1e-6);
//! ```

use core::f64::consts::{FRAC_PI_2, TAU};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sslplan_trajectory::{DVec2, Limits, Request2d, Traj1d};

/// Which distribution [`requests`] draws from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Workload {
    /// Positions uniform in the 12 x 9 m field, start speed up to 3 m/s in a uniform
    /// direction, vmax 3 m/s, amax 3 m/s^2: what a planner asks for on the field.
    Field,
    /// Positions uniform in 40 x 40 m, start speed up to 6 m/s (beyond vmax too), vmax
    /// uniform in [0.1, 8) m/s and amax in [0.1, 10) m/s^2.
    Wide,
}

/// One random 2D request, with a uniform number for sampling and switch times.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Request {
    /// Start position (m).
    pub s0: DVec2,
    /// Start velocity (m/s).
    pub v0: DVec2,
    /// Target position (m).
    pub s1: DVec2,
    /// Limits (m/s, m/s^2).
    pub limits: Limits,
    /// Uniform in [0, 1): the fraction of the total time to sample or switch at.
    pub frac: f64,
}

impl Request {
    /// The request as [`sslplan_trajectory::Traj2d::new_batch`] takes it.
    pub fn request2d(&self) -> Request2d {
        Request2d {
            s0: self.s0,
            v0: self.v0,
            s1: self.s1,
            limits: self.limits,
        }
    }
}

/// `count` requests of the `workload` from `seed` (ChaCha8), the same for the same seed.
pub fn requests(count: usize, seed: u64, workload: Workload) -> Vec<Request> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (w, h, top_speed) = match workload {
        Workload::Field => (6.0, 4.5, 3.0),
        Workload::Wide => (20.0, 20.0, 6.0),
    };
    let field_limits = Limits {
        vmax: 3.0,
        amax: 3.0,
    };
    (0..count)
        .map(|_| {
            let s0 = DVec2::new(rng.random_range(-w..w), rng.random_range(-h..h));
            let s1 = DVec2::new(rng.random_range(-w..w), rng.random_range(-h..h));
            let speed = rng.random_range(0.0..top_speed);
            let dir = rng.random_range(0.0..TAU);
            let limits = match workload {
                Workload::Field => field_limits,
                Workload::Wide => Limits {
                    vmax: rng.random_range(0.1..8.0),
                    amax: rng.random_range(0.1..10.0),
                },
            };
            Request {
                s0,
                v0: DVec2::from_angle(dir) * speed,
                s1,
                limits,
                frac: rng.random_range(0.0..1.0),
            }
        })
        .collect()
}

/// The baseline and reference of the 2D synchronization: the split angle `alpha` by a plain
/// 60-step bisection over `[0, pi/2]` on the time difference of the two axes, each a 1D
/// trajectory with its share (`cos alpha`, `sin alpha`, at least 1e-12) of the limits and
/// no overspeed clamp. Returns both axes at the final angle; `None` when a share's limits
/// or an axis are invalid (bad input).
#[inline]
pub fn bisection_2d(s0: DVec2, v0: DVec2, s1: DVec2, l: Limits) -> Option<(Traj1d, Traj1d)> {
    let axis = |s0: f64, v0: f64, s1: f64, share: f64| {
        let share = share.max(1e-12);
        let limits = Limits::new(l.vmax * share, l.amax * share).ok()?;
        Traj1d::new_unclamped(s0, v0, s1, limits).ok()
    };
    let both = |alpha: f64| {
        let (sin, cos) = f64::sin_cos(alpha);
        Some((axis(s0.x, v0.x, s1.x, cos)?, axis(s0.y, v0.y, s1.y, sin)?))
    };
    let (mut lo, mut hi) = (0.0, FRAC_PI_2);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        let (x, y) = both(mid)?;
        if x.total_time() > y.total_time() {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    both(0.5 * (lo + hi))
}

/// The total time of [`bisection_2d`] (s): the later axis.
pub fn bisection_total_time(s0: DVec2, v0: DVec2, s1: DVec2, l: Limits) -> Option<f64> {
    bisection_2d(s0, v0, s1, l).map(|(x, y)| x.total_time().max(y.total_time()))
}

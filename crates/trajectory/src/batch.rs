//! Batched 2D generation: the split searches of [`LANES`] trajectories in lockstep.
//!
//! [`Traj2d::new_batch`] runs the fast search of [`Traj2d::new`] (first guess, then the
//! safeguarded Newton iteration on `ln tan alpha`; see the `two_d` module docs) for
//! [`LANES`] requests side by side: each round evaluates the axis times of every lane that
//! has not stopped yet, then takes one step of each lane's search. The lanes' evaluations
//! are independent, so the processor overlaps their long chains of divisions and square
//! roots, which one search alone has to wait for. Each lane performs the single call's
//! operations in the same order (the same `Synchronization::eval` and `FastSearch::step`), so every
//! trajectory is bit for bit the single call's; building the axes, the verification and
//! the rare verified search are the single call's code. Requests with a bad input or an
//! axis at rest on its target take the single call.

use crate::one_d::{Axis, InvLimits};
use crate::two_d::{check_inputs, clamp_overspeed_2d, first_guess, FastSearch, Synchronization};
use crate::{DVec2, Limits, Traj2d, TrajError};

/// Requests searched together by [`Traj2d::new_batch`].
pub const LANES: usize = 4;

/// One 2D request of [`Traj2d::new_batch`]: from `s0` (m) with velocity `v0` (m/s) to rest at
/// `s1` (m) under `limits`, as the arguments of [`Traj2d::new`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Request2d {
    /// Start position (m).
    pub s0: DVec2,
    /// Start velocity (m/s).
    pub v0: DVec2,
    /// Target position (m), reached at rest.
    pub s1: DVec2,
    /// Velocity and acceleration limits (m/s, m/s^2).
    pub limits: Limits,
}

impl Traj2d {
    /// Generates one trajectory per request into `out`, each exactly what
    /// [`Traj2d::new`] gives for it (the same bits), [`LANES`] searches at a time; see the
    /// module docs. Handles `min(requests.len(), out.len())` requests and returns that
    /// number. Allocates nothing.
    ///
    /// ```
    /// use sslplan_trajectory::{DVec2, Limits, Request2d, Traj2d};
    /// let limits = Limits::new(3.0, 3.0)?;
    /// let requests: Vec<Request2d> = (0..10)
    ///     .map(|i| Request2d {
    ///         s0: DVec2::ZERO,
    ///         v0: DVec2::new(1.0, 0.0),
    ///         s1: DVec2::new(i as f64, 2.0),
    ///         limits,
    ///     })
    ///     .collect();
    /// let mut out = vec![Traj2d::new(DVec2::ZERO, DVec2::ZERO, DVec2::ZERO, limits); 10];
    /// assert_eq!(Traj2d::new_batch(&requests, &mut out), 10);
    /// for (r, t) in requests.iter().zip(&out) {
    ///     assert_eq!(*t, Traj2d::new(r.s0, r.v0, r.s1, r.limits));
    /// }
    /// # Ok::<(), sslplan_trajectory::TrajError>(())
    /// ```
    pub fn new_batch(requests: &[Request2d], out: &mut [Result<Traj2d, TrajError>]) -> usize {
        let n = requests.len().min(out.len());
        for (reqs, outs) in requests[..n].chunks(LANES).zip(out[..n].chunks_mut(LANES)) {
            generate_chunk(reqs, outs);
        }
        n
    }
}

/// One chunk of at most [`LANES`] requests.
#[inline(always)]
fn generate_chunk(reqs: &[Request2d], out: &mut [Result<Traj2d, TrajError>]) {
    let mut lanes: [Option<Lane>; LANES] = [None; LANES];
    for (lane, r) in lanes.iter_mut().zip(reqs) {
        *lane = Lane::new(r);
    }
    // The searches in lockstep, each until it stops (at most MAX_ITER evaluations).
    let mut running = lanes.iter().filter(|l| l.is_some()).count();
    while running > 0 {
        for lane in lanes.iter_mut().flatten() {
            if lane.tan.is_none() {
                let e = lane.sync.eval(lane.search.tan);
                if let Some(tan) = lane.search.step(&e) {
                    lane.tan = Some(tan);
                    running -= 1;
                }
            }
        }
    }
    for ((lane, r), o) in lanes.iter().zip(reqs).zip(out.iter_mut()) {
        match (lane, lane.and_then(|l| l.tan)) {
            (Some(lane), Some(tan)) => {
                // Built in place, as in Traj2d::new.
                *o = Ok(Traj2d::EMPTY);
                if let Ok(t) = o {
                    let (vmax, amax) = (r.limits.vmax, r.limits.amax);
                    t.build_verified(tan, r.s0, lane.v0, r.s1, vmax, amax);
                    if let Err(e) = t.check() {
                        *o = Err(e);
                    }
                }
            }
            _ => *o = Traj2d::new(r.s0, r.v0, r.s1, r.limits),
        }
    }
}

/// One request's search in a chunk.
#[derive(Clone, Copy)]
struct Lane {
    /// The start velocity after the overspeed clamp (m/s).
    v0: DVec2,
    sync: Synchronization,
    search: FastSearch,
    /// The search's result, once it has stopped.
    tan: Option<f64>,
}

impl Lane {
    /// The lane of a request with valid inputs and no axis at rest on its target; `None`
    /// for the others, which take the single call.
    #[inline(always)]
    fn new(r: &Request2d) -> Option<Lane> {
        check_inputs(r.s0, r.v0, r.s1, r.limits).ok()?;
        let v0 = clamp_overspeed_2d(r.v0, r.limits.vmax);
        let x = Axis::new(r.s0.x, v0.x, r.s1.x);
        let y = Axis::new(r.s0.y, v0.y, r.s1.y);
        if x.at_rest_on_target() || y.at_rest_on_target() {
            return None;
        }
        let l = InvLimits::new(r.limits.vmax, r.limits.amax);
        let guess = first_guess(&x, &y, &l);
        Some(Lane {
            v0,
            sync: Synchronization { x, y, l },
            search: FastSearch::new(guess),
            tan: None,
        })
    }
}

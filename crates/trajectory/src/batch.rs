//! Batched 2D generation: [`LANES`] split searches side by side, in vector registers.
//!
//! [`Traj2d::new_batch`] runs the fast search of [`Traj2d::new`] (first guess, then the
//! safeguarded Newton iteration on `ln tan alpha`; see the `two_d` module docs) for
//! [`LANES`] requests at once. One search alone waits on its chain of square roots and
//! divisions; the lanes' chains are independent. The lanes live in a structure of arrays
//! (`SearchLanes`), and each round evaluates the axis times and takes the search step of
//! every lane with the branch-free twins of the single call's code
//! (`Synchronization::eval_selected`, `FastSearch::step_selected`: every case computed,
//! one selected by bit masks, the same operations on the selected case, so the same bits),
//! which the compiler turns into vector instructions, two lanes each (SSE2), with no branch
//! to mispredict. A lane whose search stops takes the next request at once, so no lane
//! idles while another one needs many steps. The first guesses come before, branch-free
//! too, and each request's axes are built in place after, with the single call's code
//! (build, verification, the rare verified search). Every trajectory is bit for bit what
//! [`Traj2d::new`] gives. Requests with a bad input or an axis at rest on its target take
//! the single call.

use crate::one_d::{Axis, InvLimits};
use crate::two_d::{
    check_inputs, clamp_overspeed_2d, first_guess_selected, FastSearch, SearchLanes,
    Synchronization,
};
use crate::{DVec2, Limits, Traj2d, TrajError};

/// Searches run side by side by [`Traj2d::new_batch`].
pub const LANES: usize = crate::two_d::LANES;

/// Requests handled together (their first guesses, searches and results on the stack).
const CHUNK: usize = 64;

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
    /// [`Traj2d::new`] gives for it (the same bits), with [`LANES`] searches side by side;
    /// see the module docs. Handles `min(requests.len(), out.len())` requests and returns
    /// that number. Allocates nothing.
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
        for (reqs, outs) in requests[..n].chunks(CHUNK).zip(out[..n].chunks_mut(CHUNK)) {
            generate_chunk(reqs, outs);
        }
        n
    }
}

/// At most [`CHUNK`] requests: first guesses, searches, then the axes built in place.
#[inline(always)]
fn generate_chunk(reqs: &[Request2d], out: &mut [Result<Traj2d, TrajError>]) {
    let idle = Synchronization {
        x: Axis { d: 1.0, u: 0.0 },
        y: Axis { d: 1.0, u: 0.0 },
        l: InvLimits::new(1.0, 1.0),
    };
    // The problems and first guesses (branch-free, independent chains); `None` for the
    // requests that take the single call.
    let mut problems = [None; CHUNK];
    let mut tans = [0.0; CHUNK];
    for ((r, p), t) in reqs.iter().zip(problems.iter_mut()).zip(tans.iter_mut()) {
        *p = problem(r);
        let s = p.as_ref().unwrap_or(&idle);
        *t = first_guess_selected(&s.x, &s.y, &s.l);
    }
    // The searches, LANES side by side; a lane whose search stops takes the next request.
    let mut lanes = SearchLanes::new();
    let mut lane_request = [usize::MAX; LANES];
    let mut next = 0;
    let mut busy = 0;
    for (i, req) in lane_request.iter_mut().enumerate() {
        if take(&mut lanes, i, req, &problems, &tans, &mut next) {
            busy += 1;
        }
    }
    let (mut stops, mut results) = ([false; LANES], [0.0; LANES]);
    while busy > 0 {
        lanes.round(&mut stops, &mut results);
        for (i, req) in lane_request.iter_mut().enumerate() {
            if stops[i] && *req != usize::MAX {
                tans[*req] = results[i];
                if !take(&mut lanes, i, req, &problems, &tans, &mut next) {
                    busy -= 1;
                }
            }
        }
    }
    for (((r, o), p), &tan) in reqs.iter().zip(out.iter_mut()).zip(&problems).zip(&tans) {
        if p.is_some() {
            // Built in place, as in Traj2d::new.
            *o = Ok(Traj2d::EMPTY);
            if let Ok(t) = o {
                let v0 = clamp_overspeed_2d(r.v0, r.limits.vmax);
                let (vmax, amax) = (r.limits.vmax, r.limits.amax);
                t.build_verified(tan, r.s0, v0, r.s1, vmax, amax);
                if let Err(e) = t.check() {
                    *o = Err(e);
                }
            }
        } else {
            *o = Traj2d::new(r.s0, r.v0, r.s1, r.limits);
        }
    }
}

/// The synchronization problem of a request with valid inputs and no axis at rest on its
/// target, else `None` (the single call's cases).
#[inline(always)]
fn problem(r: &Request2d) -> Option<Synchronization> {
    check_inputs(r.s0, r.v0, r.s1, r.limits).ok()?;
    let v0 = clamp_overspeed_2d(r.v0, r.limits.vmax);
    let x = Axis::new(r.s0.x, v0.x, r.s1.x);
    let y = Axis::new(r.s0.y, v0.y, r.s1.y);
    if x.at_rest_on_target() || y.at_rest_on_target() {
        return None;
    }
    let l = InvLimits::new(r.limits.vmax, r.limits.amax);
    Some(Synchronization { x, y, l })
}

/// Puts the next request that needs a search into lane `i` (its index into `request`),
/// starting from its first guess in `tans`; false (`request` set to `usize::MAX`, the lane
/// left on its last problem) when there is none.
#[inline(always)]
fn take(
    lanes: &mut SearchLanes,
    i: usize,
    request: &mut usize,
    problems: &[Option<Synchronization>; CHUNK],
    tans: &[f64; CHUNK],
    next: &mut usize,
) -> bool {
    while *next < CHUNK {
        let j = *next;
        *next += 1;
        if let Some(p) = &problems[j] {
            lanes.set(i, p, FastSearch::new(tans[j]));
            *request = j;
            return true;
        }
    }
    *request = usize::MAX;
    false
}

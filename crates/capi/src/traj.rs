//! Trajectories as fixed-size structs that the caller owns (on its stack, in its arrays):
//! 1D, synchronized 2D, orientation, and the composed two-part trajectory a plan returns.
//!
//! Each struct holds the Rust trajectory (`Copy`, no pointers) and a tag in its last word
//! that says it was filled by its `_new` function; a zeroed or never filled struct is an
//! invalid argument instead of garbage. They may be copied with `memcpy` or assignment and
//! need no freeing. Thread safety: they are plain data, so any number of threads may sample
//! one concurrently; filling one while another thread reads it is a data race.

use core::mem::{align_of, size_of, MaybeUninit};
use sslplan_trajectory::{Composed2d, Traj1d, Traj2d, TrajOrientation};

use crate::geom::{sample_time, sslplan_limits, sslplan_state1d, sslplan_state2d, sslplan_vec2};
use crate::status::{guard, invalid, read, sslplan_status, write, Failure};

/// Size of `sslplan_traj1d` in 64-bit words.
pub const SSLPLAN_TRAJ1D_WORDS: usize = 20;
/// Size of `sslplan_traj2d` in 64-bit words.
pub const SSLPLAN_TRAJ2D_WORDS: usize = 40;
/// Size of `sslplan_traj_orientation` in 64-bit words.
pub const SSLPLAN_TRAJ_ORIENTATION_WORDS: usize = 20;
/// Size of `sslplan_composed2d` in 64-bit words.
pub const SSLPLAN_COMPOSED2D_WORDS: usize = 80;

/// A 1D time-optimal trajectory to rest (m, m/s, m/s^2), filled by `sslplan_traj1d_new`.
/// Opaque contents; copy freely, never free.
#[repr(C)]
pub struct sslplan_traj1d {
    _opaque: MaybeUninit<[u64; SSLPLAN_TRAJ1D_WORDS]>,
}

/// A synchronized 2D time-optimal trajectory to rest (m, m/s, m/s^2), filled by
/// `sslplan_traj2d_new`. Opaque contents; copy freely, never free.
#[repr(C)]
pub struct sslplan_traj2d {
    _opaque: MaybeUninit<[u64; SSLPLAN_TRAJ2D_WORDS]>,
}

/// An orientation trajectory (rad, rad/s, rad/s^2) turning the short way, filled by
/// `sslplan_traj_orientation_new`. Opaque contents; copy freely, never free.
#[repr(C)]
pub struct sslplan_traj_orientation {
    _opaque: MaybeUninit<[u64; SSLPLAN_TRAJ_ORIENTATION_WORDS]>,
}

/// A planned 2D trajectory (m, m/s, m/s^2): a first trajectory until a switch time, then
/// a second one to the destination (the direct plan has no second part). Filled by the
/// team planner. Opaque contents; copy freely, never free.
#[repr(C)]
pub struct sslplan_composed2d {
    _opaque: MaybeUninit<[u64; SSLPLAN_COMPOSED2D_WORDS]>,
}

/// Marks a struct filled by this library ("SSLPLAN" and the layout version 1).
const TAG: u64 = 0x5353_4c50_4c41_4e01;

/// A C struct that stores one Rust trajectory `T` followed, in its last word, by [`TAG`].
pub(crate) trait Stored: Sized {
    /// The Rust trajectory inside.
    type Inner: Copy;
    /// What the C side calls it, for messages.
    const NAME: &'static str;
    /// The functions that fill it, for messages.
    const FILLED_BY: &'static str;

    /// Writes `value` and the tag into `*out`.
    ///
    /// # Safety
    /// `out` is valid for writes of `Self`.
    #[inline]
    unsafe fn put(out: *mut Self, value: Self::Inner) {
        const { assert!(size_of::<Self::Inner>() + 8 <= size_of::<Self>()) };
        const { assert!(align_of::<Self::Inner>() <= align_of::<Self>()) };
        const { assert!(size_of::<Self>() % 8 == 0) };
        // SAFETY: the value fits before the last word (asserted above) and is aligned.
        unsafe {
            out.cast::<Self::Inner>().write(value);
            out.cast::<u64>().add(size_of::<Self>() / 8 - 1).write(TAG);
        }
    }

    /// The trajectory in `*p` (borrowed, not copied), checking the tag.
    ///
    /// # Safety
    /// `p` is NULL or valid for reads of `Self` during `'a`.
    #[inline]
    unsafe fn get<'a>(p: *const Self, name: &str) -> Result<&'a Self::Inner, Failure> {
        let p: *const Self = unsafe { read(p, name) }?;
        // SAFETY: `p` is valid; the tag word lies within `Self`, the value at its start,
        // written by `put` (a byte copy of a filled struct holds the same bytes).
        unsafe {
            if p.cast::<u64>().add(size_of::<Self>() / 8 - 1).read() != TAG {
                return Err(invalid(format_args!(
                    "{name} was not filled by {} (a {} the library never wrote)",
                    Self::FILLED_BY,
                    Self::NAME
                )));
            }
            Ok(&*p.cast::<Self::Inner>())
        }
    }

    /// Stores `value` into the output `out`, failing on NULL.
    ///
    /// # Safety
    /// `out` is NULL or valid for writes of `Self`.
    #[inline]
    unsafe fn store(out: *mut Self, name: &str, value: Self::Inner) -> Result<(), Failure> {
        if out.is_null() {
            return Err(crate::status::null(name));
        }
        // SAFETY: non-null, writable by the caller's guarantee.
        unsafe { Self::put(out, value) };
        Ok(())
    }
}

impl Stored for sslplan_traj1d {
    type Inner = Traj1d;
    const NAME: &'static str = "sslplan_traj1d";
    const FILLED_BY: &'static str = "sslplan_traj1d_new";
}
impl Stored for sslplan_traj2d {
    type Inner = Traj2d;
    const NAME: &'static str = "sslplan_traj2d";
    const FILLED_BY: &'static str = "sslplan_traj2d_new";
}
impl Stored for sslplan_traj_orientation {
    type Inner = TrajOrientation;
    const NAME: &'static str = "sslplan_traj_orientation";
    const FILLED_BY: &'static str = "sslplan_traj_orientation_new or a plan";
}
impl Stored for sslplan_composed2d {
    type Inner = Composed2d;
    const NAME: &'static str = "sslplan_composed2d";
    const FILLED_BY: &'static str = "sslplan_composed2d_new or a plan";
}

/// Fills `*out` with the time-optimal 1D trajectory from position `s0` (m) and velocity
/// `v0` (m/s) to rest at `s1` (m) under `limits`. A start speed above `vmax` by less than
/// 0.2 m/s is treated as `vmax`; a larger one is braked at `amax` first.
///
/// Errors: `SSLPLAN_ERROR_NULL_POINTER` (`out`), `SSLPLAN_ERROR_INVALID_ARGUMENT` (a value
/// NaN, infinite or beyond 1e6 in magnitude; a limit not in [1e-15, 1e15]).
/// No allocation. Thread safety: any thread; `*out` must not be read by another thread
/// meanwhile.
///
/// # Safety
/// `out` is NULL or valid for writes of `sslplan_traj1d`.
#[no_mangle]
pub unsafe extern "C" fn sslplan_traj1d_new(
    s0: f64,
    v0: f64,
    s1: f64,
    limits: sslplan_limits,
    out: *mut sslplan_traj1d,
) -> sslplan_status {
    guard("sslplan_traj1d_new", || {
        let t = Traj1d::new(s0, v0, s1, limits.to_rust()?)?;
        unsafe { sslplan_traj1d::store(out, "out", t) }
    })
}

/// Writes the state of `*traj` at time `t` (s from its start) to `*out` (m, m/s, m/s^2).
/// Before 0 it is the start state, after the end the target at rest.
///
/// Errors: a NULL pointer; `t` NaN or `*traj` not filled by `sslplan_traj1d_new`.
/// No allocation. Thread safety: any thread, concurrently on the same trajectory.
///
/// # Safety
/// `traj` is NULL or valid for reads, `out` NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn sslplan_traj1d_sample(
    traj: *const sslplan_traj1d,
    t: f64,
    out: *mut sslplan_state1d,
) -> sslplan_status {
    guard("sslplan_traj1d_sample", || {
        let traj = unsafe { sslplan_traj1d::get(traj, "traj") }?;
        let t = sample_time(t)?;
        unsafe { write(out, "out", traj.state(t).into()) }
    })
}

/// Writes the duration of `*traj` (s) to `*out`.
///
/// Errors: a NULL pointer; `*traj` not filled by `sslplan_traj1d_new`.
/// No allocation. Thread safety: any thread, concurrently on the same trajectory.
///
/// # Safety
/// `traj` is NULL or valid for reads, `out` NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn sslplan_traj1d_total_time(
    traj: *const sslplan_traj1d,
    out: *mut f64,
) -> sslplan_status {
    guard("sslplan_traj1d_total_time", || {
        let traj = unsafe { sslplan_traj1d::get(traj, "traj") }?;
        unsafe { write(out, "out", traj.total_time()) }
    })
}

/// Fills `*out` with the synchronized time-optimal 2D trajectory from `s0` (m) with
/// velocity `v0` (m/s) to rest at `s1` (m) under `limits` (both axes arrive together and
/// `|a| <= amax`). A start speed above `vmax` by less than 0.2 m/s is scaled to `vmax`.
///
/// Errors: `SSLPLAN_ERROR_NULL_POINTER` (`out`), `SSLPLAN_ERROR_INVALID_ARGUMENT` (a
/// component NaN, infinite or beyond 1e6 in magnitude; a limit not in [1e-15, 1e15]).
/// No allocation. Thread safety: any thread; `*out` must not be read by another thread
/// meanwhile.
///
/// # Safety
/// `out` is NULL or valid for writes of `sslplan_traj2d`.
#[no_mangle]
pub unsafe extern "C" fn sslplan_traj2d_new(
    s0: sslplan_vec2,
    v0: sslplan_vec2,
    s1: sslplan_vec2,
    limits: sslplan_limits,
    out: *mut sslplan_traj2d,
) -> sslplan_status {
    guard("sslplan_traj2d_new", || {
        let t = Traj2d::new(s0.into(), v0.into(), s1.into(), limits.to_rust()?)?;
        unsafe { sslplan_traj2d::store(out, "out", t) }
    })
}

/// Writes the state of `*traj` at time `t` (s from its start) to `*out` (m, m/s, m/s^2).
/// Before 0 it is the start state, after the end the target at rest.
///
/// Errors: a NULL pointer; `t` NaN or `*traj` not filled by `sslplan_traj2d_new`.
/// No allocation. Thread safety: any thread, concurrently on the same trajectory.
///
/// # Safety
/// `traj` is NULL or valid for reads, `out` NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn sslplan_traj2d_sample(
    traj: *const sslplan_traj2d,
    t: f64,
    out: *mut sslplan_state2d,
) -> sslplan_status {
    guard("sslplan_traj2d_sample", || {
        let traj = unsafe { sslplan_traj2d::get(traj, "traj") }?;
        let t = sample_time(t)?;
        unsafe { write(out, "out", traj.state(t).into()) }
    })
}

/// Writes the duration of `*traj` (s) to `*out`.
///
/// Errors: a NULL pointer; `*traj` not filled by `sslplan_traj2d_new`.
/// No allocation. Thread safety: any thread, concurrently on the same trajectory.
///
/// # Safety
/// `traj` is NULL or valid for reads, `out` NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn sslplan_traj2d_total_time(
    traj: *const sslplan_traj2d,
    out: *mut f64,
) -> sslplan_status {
    guard("sslplan_traj2d_total_time", || {
        let traj = unsafe { sslplan_traj2d::get(traj, "traj") }?;
        unsafe { write(out, "out", traj.total_time()) }
    })
}

/// Fills `*out` with the orientation trajectory from angle `s0` (rad) and angular
/// velocity `v0` (rad/s) to rest at `s1` (rad), the short way round, under angular
/// `limits` (rad/s, rad/s^2). The angles may be any finite number.
///
/// Errors: `SSLPLAN_ERROR_NULL_POINTER` (`out`), `SSLPLAN_ERROR_INVALID_ARGUMENT` (NaN or
/// infinite angles, `v0` beyond 1e6 rad/s, a limit not in [1e-15, 1e15]).
/// No allocation. Thread safety: any thread; `*out` must not be read by another thread
/// meanwhile.
///
/// # Safety
/// `out` is NULL or valid for writes of `sslplan_traj_orientation`.
#[no_mangle]
pub unsafe extern "C" fn sslplan_traj_orientation_new(
    s0: f64,
    v0: f64,
    s1: f64,
    limits: sslplan_limits,
    out: *mut sslplan_traj_orientation,
) -> sslplan_status {
    guard("sslplan_traj_orientation_new", || {
        let t = TrajOrientation::new(s0, v0, s1, limits.to_rust()?)?;
        unsafe { sslplan_traj_orientation::store(out, "out", t) }
    })
}

/// Writes the state of `*traj` at time `t` (s) to `*out`: the angle wrapped to (-pi, pi]
/// (rad), angular velocity (rad/s) and acceleration (rad/s^2).
///
/// Errors: a NULL pointer; `t` NaN or `*traj` not filled by `sslplan_traj_orientation_new`.
/// No allocation. Thread safety: any thread, concurrently on the same trajectory.
///
/// # Safety
/// `traj` is NULL or valid for reads, `out` NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn sslplan_traj_orientation_sample(
    traj: *const sslplan_traj_orientation,
    t: f64,
    out: *mut sslplan_state1d,
) -> sslplan_status {
    guard("sslplan_traj_orientation_sample", || {
        let traj = unsafe { sslplan_traj_orientation::get(traj, "traj") }?;
        let t = sample_time(t)?;
        unsafe { write(out, "out", traj.state(t).into()) }
    })
}

/// Writes the duration of `*traj` (s) to `*out`.
///
/// Errors: a NULL pointer; `*traj` not filled by `sslplan_traj_orientation_new`.
/// No allocation. Thread safety: any thread, concurrently on the same trajectory.
///
/// # Safety
/// `traj` is NULL or valid for reads, `out` NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn sslplan_traj_orientation_total_time(
    traj: *const sslplan_traj_orientation,
    out: *mut f64,
) -> sslplan_status {
    guard("sslplan_traj_orientation_total_time", || {
        let traj = unsafe { sslplan_traj_orientation::get(traj, "traj") }?;
        unsafe { write(out, "out", traj.total_time()) }
    })
}

/// Writes the state of a planned trajectory at time `t` (s from the plan's start) to
/// `*out` (m, m/s, m/s^2): the first part until the switch time, then the second part;
/// before 0 the start, after the end the destination at rest.
///
/// Errors: a NULL pointer; `t` NaN or `*traj` not filled by a plan.
/// No allocation. Thread safety: any thread, concurrently on the same trajectory.
///
/// # Safety
/// `traj` is NULL or valid for reads, `out` NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn sslplan_composed2d_sample(
    traj: *const sslplan_composed2d,
    t: f64,
    out: *mut sslplan_state2d,
) -> sslplan_status {
    guard("sslplan_composed2d_sample", || {
        let traj = unsafe { sslplan_composed2d::get(traj, "traj") }?;
        let t = sample_time(t)?;
        unsafe { write(out, "out", traj.state(t).into()) }
    })
}

/// Writes the duration of a planned trajectory (s) to `*out`.
///
/// Errors: a NULL pointer; `*traj` not filled by a plan.
/// No allocation. Thread safety: any thread, concurrently on the same trajectory.
///
/// # Safety
/// `traj` is NULL or valid for reads, `out` NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn sslplan_composed2d_total_time(
    traj: *const sslplan_composed2d,
    out: *mut f64,
) -> sslplan_status {
    guard("sslplan_composed2d_total_time", || {
        let traj = unsafe { sslplan_composed2d::get(traj, "traj") }?;
        unsafe { write(out, "out", traj.total_time()) }
    })
}

/// Writes the switch time of a planned trajectory (s from its start; its total time when
/// it has no second part) to `*out`.
///
/// Errors: a NULL pointer; `*traj` not filled by a plan.
/// No allocation. Thread safety: any thread, concurrently on the same trajectory.
///
/// # Safety
/// `traj` is NULL or valid for reads, `out` NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn sslplan_composed2d_switch_time(
    traj: *const sslplan_composed2d,
    out: *mut f64,
) -> sslplan_status {
    guard("sslplan_composed2d_switch_time", || {
        let traj = unsafe { sslplan_composed2d::get(traj, "traj") }?;
        unsafe { write(out, "out", traj.t_switch()) }
    })
}

/// Fills `*out` with the composition: follow `*first` until `t_switch` (s, clamped to its
/// duration), then the 2D trajectory from its state there to rest at `dest` (m) under
/// `limits` (the planner's two-part candidate, section 2.4 of the design paper).
///
/// Errors: a NULL pointer; `*first` not filled by `sslplan_traj2d_new`; `t_switch` or
/// `dest` NaN or infinite, `dest` beyond 1e6, a limit not in [1e-15, 1e15].
/// No allocation. Thread safety: any thread; `*out` must not be read by another thread
/// meanwhile.
///
/// # Safety
/// `first` is NULL or valid for reads, `out` NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn sslplan_composed2d_new(
    first: *const sslplan_traj2d,
    t_switch: f64,
    dest: sslplan_vec2,
    limits: sslplan_limits,
    out: *mut sslplan_composed2d,
) -> sslplan_status {
    guard("sslplan_composed2d_new", || {
        let first = unsafe { sslplan_traj2d::get(first, "first") }?;
        let c = Composed2d::new(*first, t_switch, dest.into(), limits.to_rust()?)?;
        unsafe { sslplan_composed2d::store(out, "out", c) }
    })
}

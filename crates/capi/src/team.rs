//! The team planner as an opaque handle: a world snapshot and one move request per robot
//! in, one plan per request out (caller-provided arrays).

use core::mem::{size_of, MaybeUninit};
use std::os::raw::c_char;

use ::sslplan_world::{Field, Limits, WorldSnapshot};
use sslplan_planner::{
    MoveRequest, PlanResult, RobotPlan, Safety, TeamModel, TeamPlanError, TeamPlanner,
};

use crate::geom::{sslplan_limits, sslplan_vec2};
use crate::status::{
    fail, guard, invalid, null, read, slice, sslplan_status, write, Failure, Out,
    SSLPLAN_ERROR_INVALID_ARGUMENT, SSLPLAN_ERROR_NO_PLAN, SSLPLAN_ERROR_SIZE, SSLPLAN_OK,
};
use crate::traj::{sslplan_composed2d, sslplan_traj_orientation, Stored};
use crate::world::{fill_snapshot, sslplan_field, sslplan_world};

/// Size of `sslplan_team_model` in 64-bit words.
pub const SSLPLAN_TEAM_MODEL_WORDS: usize = 128;

/// Every number that turns a world snapshot into obstacles and limits, and the planner's
/// parameters: filled with the defaults by `sslplan_team_model_default`, changed with the
/// `sslplan_team_model_set_*` functions. Opaque contents; copy freely, never free.
#[repr(C)]
pub struct sslplan_team_model {
    _opaque: MaybeUninit<[u64; SSLPLAN_TEAM_MODEL_WORDS]>,
}

impl Stored for sslplan_team_model {
    type Inner = TeamModel;
    const NAME: &'static str = "sslplan_team_model";
    const FILLED_BY: &'static str = "sslplan_team_model_default";
}

const _: () = assert!(size_of::<TeamModel>() + 8 <= size_of::<sslplan_team_model>());

/// Most move requests per planning call.
pub const SSLPLAN_MAX_REQUESTS: usize = 32;

/// `sslplan_move_request.options`: `orientation` is set.
pub const SSLPLAN_MOVE_ORIENTATION: u32 = 1;
/// `sslplan_move_request.options`: `limits` is set (else the model's).
pub const SSLPLAN_MOVE_LIMITS: u32 = 2;
/// `sslplan_move_request.options`: `priority` is set (else the id).
pub const SSLPLAN_MOVE_PRIORITY: u32 = 4;

/// Safety verdict: no collision soon, drive the trajectory.
pub const SSLPLAN_SAFETY_FREE: u32 = 0;
/// Safety verdict: a collision is ahead, drive with `safety_vmax`.
pub const SSLPLAN_SAFETY_REDUCE_SPEED: u32 = 1;
/// Safety verdict: too close and too fast, brake as hard as possible.
pub const SSLPLAN_SAFETY_EMERGENCY_BRAKE: u32 = 2;

/// Length of `sslplan_plan.message` (bytes, with the terminating NUL).
pub const SSLPLAN_PLAN_MESSAGE_LEN: usize = 128;

/// Where one of our robots should go this frame.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct sslplan_move_request {
    /// The robot's id (of the planner's team).
    pub id: u32,
    /// Which optional fields are set: `SSLPLAN_MOVE_*` flags or-ed together.
    pub options: u32,
    /// Destination (m).
    pub dest: sslplan_vec2,
    /// Target orientation (rad), with `SSLPLAN_MOVE_ORIENTATION`.
    pub orientation: f64,
    /// Velocity and acceleration limits (m/s, m/s^2), with `SSLPLAN_MOVE_LIMITS`.
    pub limits: sslplan_limits,
    /// Priority (higher ones neglect lower ones' planned paths), with
    /// `SSLPLAN_MOVE_PRIORITY`.
    pub priority: u32,
}

/// The plan of one request. With `status` other than `SSLPLAN_OK` the robot must stop
/// (`SSLPLAN_ERROR_NO_PLAN`: not seen, requested twice, halted;
/// `SSLPLAN_ERROR_INVALID_ARGUMENT`: a bad number in the world or the request; `message`
/// says which) and the other fields are zero.
#[repr(C)]
pub struct sslplan_plan {
    /// The robot's id.
    pub id: u32,
    /// `SSLPLAN_OK`, or why there is no plan.
    pub status: sslplan_status,
    /// The chosen trajectory (m, m/s, m/s^2; time 0 is the snapshot's time).
    pub trajectory: sslplan_composed2d,
    /// Its intermediate destination (m), when `has_intermediate_destination`.
    pub intermediate_destination: sslplan_vec2,
    /// Non-zero when the plan goes through an intermediate destination.
    pub has_intermediate_destination: u32,
    /// `SSLPLAN_SAFETY_FREE`, `SSLPLAN_SAFETY_REDUCE_SPEED` or `SSLPLAN_SAFETY_EMERGENCY_BRAKE`.
    pub safety: u32,
    /// With `SSLPLAN_SAFETY_REDUCE_SPEED`: the reduced velocity limit (m/s).
    pub safety_vmax: f64,
    /// Time to the collision the safety verdict is about (s); 0 when free.
    pub time_to_collision: f64,
    /// The destination used (m): the requested one, moved out of defense areas and into
    /// the field.
    pub dest: sslplan_vec2,
    /// The orientation trajectory (rad, rad/s; time 0 is the snapshot's time) from the seen
    /// orientation to the requested one, when `has_orientation`.
    pub orientation: sslplan_traj_orientation,
    /// Non-zero when the request named an orientation and the robot has a plan.
    pub has_orientation: u32,
    /// Non-zero when the planner asked to slow down but the slowed plan was found less
    /// safe, so the verdict is free.
    pub slow_down_waived: u32,
    /// Wall-clock time of this robot's planning (ms).
    pub clock_ms: f64,
    /// CPU time of this robot's planning (ms).
    pub cpu_ms: f64,
    /// Why there is no plan (NUL-terminated; empty with `SSLPLAN_OK`).
    pub message: [c_char; SSLPLAN_PLAN_MESSAGE_LEN],
}

/// A team planner: one per team (or per thread), used by one thread at a time. Opaque;
/// created by `sslplan_team_planner_new`, freed by `sslplan_team_planner_free`.
pub struct sslplan_team_planner {
    planner: TeamPlanner,
    /// The snapshot of the last call; its buffers are reused.
    snapshot: WorldSnapshot,
    /// The requests of the last call; the buffer is reused.
    requests: Vec<MoveRequest>,
}

/// Fills `*out` with the field geometry of a division (`SSLPLAN_DIVISION_A` or `_B`).
///
/// Errors: `out` NULL, an unknown division. Thread safety: any thread.
///
/// # Safety
/// `out` is NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn sslplan_field_default(
    division: u32,
    out: *mut sslplan_field,
) -> sslplan_status {
    guard("sslplan_field_default", || {
        let field = Field::of(crate::passing::division(division)?);
        unsafe { write(out, "out", field.into()) }
    })
}

/// Fills `*out` with the default team model (the one the simulator, the benchmarks and
/// `sslplan run` use).
///
/// Errors: `out` NULL. No allocation. Thread safety: any thread.
///
/// # Safety
/// `out` is NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn sslplan_team_model_default(
    out: *mut sslplan_team_model,
) -> sslplan_status {
    guard("sslplan_team_model_default", || unsafe {
        sslplan_team_model::store(out, "out", TeamModel::default())
    })
}

/// Sets the limits of a request that names none: translational `limits` (m/s, m/s^2)
/// and rotational `rot_limits` for the orientation (rad/s, rad/s^2).
///
/// Errors: `model` NULL or not filled by `sslplan_team_model_default`; a limit not in
/// [1e-15, 1e15]. Thread safety: any thread; `*model` must not be read meanwhile.
///
/// # Safety
/// `model` is NULL or valid for reads and writes.
#[no_mangle]
pub unsafe extern "C" fn sslplan_team_model_set_limits(
    model: *mut sslplan_team_model,
    limits: sslplan_limits,
    rot_limits: sslplan_limits,
) -> sslplan_status {
    guard("sslplan_team_model_set_limits", || {
        let mut m = *unsafe { sslplan_team_model::get(model, "model") }?;
        m.limits = limits.to_rust()?;
        m.rot_limits = rot_limits.to_rust()?;
        unsafe { sslplan_team_model::put(model, m) };
        Ok(())
    })
}

/// Creates a team planner for `team` (`SSLPLAN_TEAM_BLUE` or `_YELLOW`) with `*model`
/// and writes its handle to `*out`. Free it with `sslplan_team_planner_free`.
///
/// Errors: a NULL pointer, an unknown team, a model the planner rejects (the message says
/// which number). Allocates the planner. Thread safety: any thread.
///
/// # Safety
/// `model` is NULL or valid for reads, `out` NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn sslplan_team_planner_new(
    team: u32,
    model: *const sslplan_team_model,
    out: *mut *mut sslplan_team_planner,
) -> sslplan_status {
    guard("sslplan_team_planner_new", || {
        if out.is_null() {
            return Err(null("out"));
        }
        let model = unsafe { sslplan_team_model::get(model, "model") }?;
        let team = crate::world::team(team).map_err(|e| invalid(format_args!("{e}")))?;
        let planner =
            TeamPlanner::new(team, *model).map_err(|e| invalid(format_args!("model: {e}")))?;
        let handle = Box::new(sslplan_team_planner {
            planner,
            snapshot: WorldSnapshot::new(0.0, Field::DIVISION_A),
            requests: Vec::with_capacity(SSLPLAN_MAX_REQUESTS),
        });
        unsafe { out.write(Box::into_raw(handle)) };
        Ok(())
    })
}

/// Frees a team planner (NULL is ignored). The handle must not be used afterwards.
///
/// Thread safety: not while another thread uses the same planner.
///
/// # Safety
/// `planner` is NULL or a handle from `sslplan_team_planner_new` not yet freed.
#[no_mangle]
pub unsafe extern "C" fn sslplan_team_planner_free(planner: *mut sslplan_team_planner) {
    if !planner.is_null() {
        // Dropping frees plain Rust data; a panic there is caught and dropped.
        let _ = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            drop(unsafe { Box::from_raw(planner) })
        }));
    }
}

/// Plans the robots of a call in parallel on a thread pool (`parallel` non-zero, the
/// default) or one after the other on the calling thread (`parallel` zero).
///
/// Errors: `planner` NULL. Thread safety: not while another thread uses the planner.
///
/// # Safety
/// `planner` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn sslplan_team_planner_set_parallel(
    planner: *mut sslplan_team_planner,
    parallel: u32,
) -> sslplan_status {
    guard("sslplan_team_planner_set_parallel", || {
        let handle = unsafe { planner.as_mut() }.ok_or_else(|| null("planner"))?;
        handle.planner.set_parallel(parallel != 0);
        Ok(())
    })
}

/// The Rust request of a C request.
fn move_request(r: &sslplan_move_request, i: usize) -> Result<MoveRequest, Failure> {
    let known = SSLPLAN_MOVE_ORIENTATION | SSLPLAN_MOVE_LIMITS | SSLPLAN_MOVE_PRIORITY;
    if r.options & !known != 0 {
        return Err(invalid(format_args!(
            "requests[{i}].options {:#x} has unknown flags",
            r.options
        )));
    }
    if !(r.dest.x.is_finite() && r.dest.y.is_finite()) {
        return Err(invalid(format_args!("requests[{i}].dest is not finite")));
    }
    let mut m = MoveRequest::new(r.id, r.dest.into());
    if r.options & SSLPLAN_MOVE_ORIENTATION != 0 {
        if !r.orientation.is_finite() {
            return Err(invalid(format_args!(
                "requests[{i}].orientation is not finite"
            )));
        }
        m = m.with_orientation(r.orientation);
    }
    if r.options & SSLPLAN_MOVE_LIMITS != 0 {
        let l = Limits::new(r.limits.vmax, r.limits.amax)
            .map_err(|e| invalid(format_args!("requests[{i}].limits: {e}")))?;
        m = m.with_limits(l);
    }
    if r.options & SSLPLAN_MOVE_PRIORITY != 0 {
        m = m.with_priority(r.priority);
    }
    Ok(m)
}

/// Copies `text` into a plan's message, cut to fit, NUL-terminated.
fn set_message(buf: &mut [c_char; SSLPLAN_PLAN_MESSAGE_LEN], text: &str) {
    let n = text.len().min(SSLPLAN_PLAN_MESSAGE_LEN - 1);
    for (d, s) in buf.iter_mut().zip(&text.as_bytes()[..n]) {
        *d = *s as c_char;
    }
    buf[n] = 0;
}

/// The C plan of one robot's plan.
fn c_plan(p: &RobotPlan) -> sslplan_plan {
    // All fields zero (valid for every field type), then the ones that apply.
    // SAFETY: sslplan_plan is plain data for which all-zero bytes are valid (status 0 is OK).
    let mut out: sslplan_plan = unsafe { MaybeUninit::zeroed().assume_init() };
    out.id = p.id;
    match &p.result {
        Ok(r) => fill_result(&mut out, r),
        Err(e) => {
            out.status = match e {
                TeamPlanError::NotSeen { .. }
                | TeamPlanError::DuplicateRequest { .. }
                | TeamPlanError::Halted => SSLPLAN_ERROR_NO_PLAN,
                _ => SSLPLAN_ERROR_INVALID_ARGUMENT,
            };
            let mut text = MessageBuf::default();
            let _ = core::fmt::write(&mut text, format_args!("{e}"));
            set_message(&mut out.message, text.as_str());
        }
    }
    if let (Ok(_), Some(o)) = (&p.result, p.orientation) {
        // SAFETY: `out.orientation` is a valid place to write.
        unsafe { sslplan_traj_orientation::put(&mut out.orientation, o) };
        out.has_orientation = 1;
    }
    out.slow_down_waived = p.slow_down_waived.into();
    out.clock_ms = p.clock_ms;
    out.cpu_ms = p.cpu_ms;
    out
}

fn fill_result(out: &mut sslplan_plan, r: &PlanResult) {
    out.status = SSLPLAN_OK;
    // SAFETY: `out.trajectory` is a valid place to write.
    unsafe { sslplan_composed2d::put(&mut out.trajectory, r.trajectory) };
    if let Some(d) = r.intermediate_destination {
        out.intermediate_destination = d.into();
        out.has_intermediate_destination = 1;
    }
    out.dest = r.dest.into();
    (out.safety, out.safety_vmax, out.time_to_collision) = match r.safety {
        Safety::Free => (SSLPLAN_SAFETY_FREE, 0.0, 0.0),
        Safety::ReduceSpeed {
            vmax,
            time_to_collision,
            ..
        } => (SSLPLAN_SAFETY_REDUCE_SPEED, vmax, time_to_collision),
        Safety::EmergencyBrake {
            time_to_collision, ..
        } => (SSLPLAN_SAFETY_EMERGENCY_BRAKE, 0.0, time_to_collision),
    };
}

/// A message of at most `SSLPLAN_PLAN_MESSAGE_LEN - 1` bytes, built without allocation.
struct MessageBuf {
    len: usize,
    buf: [u8; SSLPLAN_PLAN_MESSAGE_LEN - 1],
}

impl Default for MessageBuf {
    fn default() -> Self {
        MessageBuf {
            len: 0,
            buf: [0; SSLPLAN_PLAN_MESSAGE_LEN - 1],
        }
    }
}

impl MessageBuf {
    fn as_str(&self) -> &str {
        // Only whole characters are written.
        core::str::from_utf8(&self.buf[..self.len]).unwrap_or("")
    }
}

impl core::fmt::Write for MessageBuf {
    fn write_str(&mut self, s: &str) -> core::fmt::Result {
        let mut take = s.len().min(self.buf.len() - self.len);
        while !s.is_char_boundary(take) {
            take -= 1;
        }
        self.buf[self.len..self.len + take].copy_from_slice(&s.as_bytes()[..take]);
        self.len += take;
        Ok(())
    }
}

/// Plans every request `requests[0..n]` in the world `*world` and writes plan `i` of
/// request `i` to `out[i]` (`out` holds `n` plans). A robot whose plan has a status
/// other than `SSLPLAN_OK` must stop. The call's own status is `SSLPLAN_OK` when the plans
/// were written, whatever their statuses.
///
/// Errors: a NULL pointer; `SSLPLAN_ERROR_SIZE` for more than `SSLPLAN_MAX_REQUESTS`
/// requests or `SSLPLAN_MAX_ROBOTS` robots; `SSLPLAN_ERROR_INVALID_ARGUMENT` for an
/// unknown code or a non-finite value in a request (then nothing is planned and `out` is
/// unchanged), or for a non-finite or absurd number in the world (then every plan in
/// `out` has that error: every robot stops). No allocation in steady state (the planner keeps its buffers).
/// Thread safety: one thread at a time per planner; different planners may plan
/// concurrently.
///
/// # Safety
/// `planner` is NULL or a live handle; `world` NULL or valid (its robots as it says);
/// `requests` and `out` NULL or valid for `n` elements.
#[no_mangle]
pub unsafe extern "C" fn sslplan_team_planner_plan(
    planner: *mut sslplan_team_planner,
    world: *const sslplan_world,
    requests: *const sslplan_move_request,
    n: usize,
    out: *mut sslplan_plan,
) -> sslplan_status {
    guard("sslplan_team_planner_plan", || {
        // SAFETY: a live handle by the caller's contract, used by this thread only.
        let handle = unsafe { planner.as_mut() }.ok_or_else(|| null("planner"))?;
        let world = unsafe { read(world, "world") }?;
        if n > SSLPLAN_MAX_REQUESTS {
            return Err(fail(
                SSLPLAN_ERROR_SIZE,
                format_args!("{n} requests, at most {SSLPLAN_MAX_REQUESTS}"),
            ));
        }
        let requests = unsafe { slice(requests, n, "requests") }?;
        let mut out = unsafe { Out::new(out, n, "out") }?;
        unsafe { fill_snapshot(world, &mut handle.snapshot) }?;
        handle.requests.clear();
        for (i, r) in requests.iter().enumerate() {
            handle.requests.push(move_request(r, i)?);
        }
        let plans = handle.planner.plan(&handle.snapshot, &handle.requests);
        for (i, p) in plans.iter().enumerate().take(n) {
            out.write(i, c_plan(p));
        }
        // A bad number in the world fails every plan; the call says so too.
        if let Some(Err(e @ TeamPlanError::InvalidSnapshot(_))) = plans.first().map(|p| &p.result) {
            return Err(invalid(format_args!("{e}")));
        }
        Ok(())
    })
}

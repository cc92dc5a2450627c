//! What the simulator holds and reports: robot states, settings, per-call and event
//! statistics, tick views for traces and pictures, and the outcome of a run.

use crate::scenario::Side;
use glam::DVec2;
use sslplan_planner::team::TeamModel;
use sslplan_planner::{ObstacleSet, Safety};
use sslplan_trajectory::{Composed2d, Limits};
use sslplan_world::BallModel;

/// Measurement noise added to what planner-controlled robots see of themselves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Noise {
    /// Standard deviation of the measured position per axis (m).
    pub pos_sigma: f64,
    /// Standard deviation of the measured velocity per axis (m/s).
    pub vel_sigma: f64,
}

/// Simulator settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimConfig {
    /// Tick length (s). Default 0.01 (100 Hz).
    pub dt: f64,
    /// How both teams turn the world into obstacles and limits, with every robot's planner
    /// parameters: the one team model of real play ([`TeamModel::default`]). The scenario's
    /// `defense_areas: false` turns the defense areas off on top of it.
    pub team: TeamModel,
    /// Measurement noise; default none (the paper's assumption: exact execution).
    pub noise: Option<Noise>,
    /// Execute each plan one tick late (the command reaches the robot a tick after it was
    /// planned). Default off.
    pub execution_delay: bool,
    /// The ball's physics (the team model's ball model is what the planners predict).
    pub ball_model: BallModel,
    /// Apply the planner's safety verdict (section 2.6) as a robot would: drive the plan with
    /// the reduced velocity limit, or brake at full deceleration on an emergency brake.
    /// Default on (a robot's firmware acts on it); off, robots follow the planned trajectory
    /// exactly, as the paper's evaluation assumes. Measured on `rows` seeds 0-9 together
    /// with the team model's margins: 0 bot crashes with it, 4 without.
    pub apply_safety: bool,
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            dt: 0.01,
            team: TeamModel::default(),
            noise: None,
            execution_delay: false,
            ball_model: BallModel::default(),
            apply_safety: true,
        }
    }
}

/// One robot's state as the simulator holds it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyState {
    /// Robot id.
    pub id: u32,
    /// Team.
    pub side: Side,
    /// Position (m).
    pub pos: DVec2,
    /// Velocity (m/s).
    pub vel: DVec2,
    /// Whether a planner controls it.
    pub planned: bool,
}

/// A planner-controlled robot's controller.
#[derive(Debug, Clone)]
pub(crate) struct Controller {
    pub(crate) body: usize,
    pub(crate) dest: DVec2,
    pub(crate) limits: Limits,
    /// The trajectory being executed and its time at the current tick (s).
    pub(crate) exec: Composed2d,
    pub(crate) exec_t: f64,
    pub(crate) reached_at: Option<f64>,
    pub(crate) has_plan: bool,
    /// The intermediate destination of the last plan, and how often it changed.
    pub(crate) intermediate: Option<DVec2>,
    pub(crate) switches: u32,
}

/// Per-call planning statistics of one run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CallStats {
    /// Planning time of every call (ms, monotonic clock), in call order.
    pub planning_ms: Vec<f64>,
    /// CPU time of the planning thread during every call (ms), in call order: unlike the
    /// clock time it does not grow when other processes take the core.
    pub planning_cpu_ms: Vec<f64>,
    /// Trajectories generated per call, in call order.
    pub trajectories: Vec<u32>,
    /// Calls that returned an error (the robot kept its previous trajectory).
    pub errors: u32,
    /// Calls whose safety verdict was a reduced velocity limit (not applied: robots follow
    /// the planned trajectory exactly).
    pub reduce_speed: u32,
    /// Calls whose safety verdict was the emergency brake (not applied, see above).
    pub emergency_brakes: u32,
    /// Calls that reset the planner's assumed state from the measurement.
    pub state_resets: u32,
    /// Grid cells the global path's searches closed per call, in call order.
    pub grid_cells: Vec<u32>,
    /// Calls that reached the planner's cap on trajectories
    /// (`PlanCounters::work_cap_hit`).
    pub trajectory_cap_hits: u32,
    /// Calls that reached the planner's cap on grid cells (`PlanCounters::grid_cap_hit`).
    pub grid_cap_hits: u32,
}

/// Event counts of one run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Events {
    /// Starts of an overlap of two robots' circles, at least one planner-controlled.
    pub contacts: u32,
    /// Contacts whose relative speed at the start exceeded [`CRASH_SPEED`].
    pub bot_crashes: u32,
    /// Times a planner-controlled robot's circle started to overlap a defense area (when
    /// defense areas are obstacles).
    pub defense_area_entries: u32,
    /// Times a planner-controlled robot's center left the field (crossed a field line into
    /// the run-off area).
    pub field_exits: u32,
}

/// One tick as seen from outside, for traces and pictures.
#[derive(Debug, Clone, Copy)]
pub struct TickView<'a> {
    /// Simulated time (s).
    pub t: f64,
    /// All robots.
    pub robots: &'a [BodyState],
    /// Ball position (m), if there is a ball.
    pub ball: Option<DVec2>,
    /// The plans made in the last tick, one per planner-controlled robot that planned
    /// successfully (empty before the first tick).
    pub plans: &'a [TickPlan],
    /// Contacts that started in the last tick.
    pub events: &'a [TickEvent],
    /// Our team's obstacles of the last tick's planning call (empty before the first).
    pub obstacles: Option<&'a ObstacleSet>,
}

/// One robot's plan of a tick, for traces and the field view.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TickPlan {
    /// Index of the robot in [`TickView::robots`].
    pub body: usize,
    /// The destination asked for (m).
    pub dest: DVec2,
    /// The chosen trajectory's intermediate destination (m); `None` for the direct one.
    pub intermediate_destination: Option<DVec2>,
    /// The chosen trajectory, starting at the planning state (time 0 = the tick).
    pub trajectory: Composed2d,
    /// The planner's safety verdict.
    pub safety: Safety,
    /// Planning time of the call (ms, monotonic clock).
    pub planning_ms: f64,
}

/// A contact between two robots that started in a tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TickEvent {
    /// Indices of the two robots in [`TickView::robots`].
    pub bodies: (usize, usize),
    /// Where (m): the middle between the two centers.
    pub pos: DVec2,
    /// Whether the contact is a bot crash ([`CRASH_SPEED`]).
    pub crash: bool,
}

/// The outcome of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunResult {
    /// Per planner-controlled robot (in scenario order): when it reached (s), if it did.
    pub reach_times: Vec<Option<f64>>,
    /// Per planner-controlled robot: distance to its destination at the end (m).
    pub final_distance: Vec<f64>,
    /// Per planner-controlled robot: executed path, one point per tick from the start.
    pub paths: Vec<Vec<DVec2>>,
    /// Per planner-controlled robot: its destination (m).
    pub dests: Vec<DVec2>,
    /// Per planner-controlled robot: time its circle overlapped another robot's (s, ticks
    /// counted after they end), including an overlap present at the start.
    pub time_inside: Vec<f64>,
    /// Per planner-controlled robot: how often the intermediate destination of its plan
    /// changed from one call to the next (to another point, or to or from none).
    pub intermediate_switches: Vec<u32>,
    /// Per planner-controlled robot: the smallest gap between its body and another robot's
    /// over the run (m, negative when they overlapped; infinite when alone).
    pub min_clearance: Vec<f64>,
    /// Simulated time at the end (s).
    pub end_time: f64,
    /// Planning calls.
    pub calls: CallStats,
    /// Collisions and rule events.
    pub events: Events,
}

impl RunResult {
    /// Whether every planner-controlled robot reached.
    pub fn all_reached(&self) -> bool {
        self.reach_times.iter().all(|t| t.is_some())
    }

    /// The latest reach time of all robots, when all reached (s).
    pub fn reach_time(&self) -> Option<f64> {
        self.reach_times
            .iter()
            .try_fold(0.0f64, |m, t| t.map(|t| m.max(t)))
    }
}

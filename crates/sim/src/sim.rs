//! The simulator: 100 Hz ticks; planner-controlled robots follow the trajectory planned in
//! their tick (exactly, as the paper assumes; with measurement noise the planner may start
//! from a wrong state, and the robot then drives the same plan from where it really is, see
//! [`executable`]; optionally one tick late); other robots rest or move with constant
//! velocity, bouncing off the field lines; the ball moves on the two-phase model. Contacts,
//! bot crashes, defense area entries and reaching are detected every tick; planning time is
//! measured around each planning call alone, with a monotonic clock.

use crate::scenario::{Motion, Scenario, Side};
use glam::DVec2;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use sslplan_planner::team::{MoveRequest, RobotPlan, TeamModel, TeamPlanner};
use sslplan_planner::{DebugCandidate, ObstacleSet, PlanResult, Safety};
use sslplan_trajectory::{Composed2d, Limits, Traj2d};
use sslplan_world::noise::standard_normal;
use sslplan_world::{
    BallModel, BallSnapshot, BallTrajectory, RobotSnapshot, Team, WorldSnapshot, ROBOT_RADIUS,
};

/// A robot has reached its destination within this distance (m) ...
pub const REACH_DISTANCE: f64 = 0.05;
/// ... at a speed below this (m/s).
pub const REACH_SPEED: f64 = 0.1;
/// A contact with a relative speed above this (m/s) is a bot crash (automatic referee).
pub const CRASH_SPEED: f64 = sslplan_world::rules::BOT_CRASH_SPEED;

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

/// A running simulation.
#[derive(Debug, Clone)]
pub struct Sim {
    scenario: Scenario,
    config: SimConfig,
    rng: ChaCha8Rng,
    bodies: Vec<BodyState>,
    controllers: Vec<Controller>,
    ball: Option<(BallTrajectory, f64)>,
    t: f64,
    tick: u64,
    contact: Vec<bool>,
    /// Per body: time overlapping another robot (s).
    inside_s: Vec<f64>,
    /// Per body: smallest gap to another robot's body so far (m).
    min_gap: Vec<f64>,
    in_defense: Vec<bool>,
    outside: Vec<bool>,
    pub(crate) calls: CallStats,
    events: Events,
    paths: Vec<Vec<DVec2>>,
    /// One team planner per side: [own, opponent].
    teams: [TeamPlanner; 2],
    /// Scratch buffers, refilled every tick.
    snapshot: WorldSnapshot,
    requests: Vec<MoveRequest>,
    tick_plans: Vec<TickPlan>,
    tick_events: Vec<TickEvent>,
}

/// The team a side plays as in the snapshots: our team is blue, the other yellow.
pub fn team_of(side: Side) -> Team {
    match side {
        Side::Own => Team::Blue,
        Side::Opponent => Team::Yellow,
    }
}

fn side_index(side: Side) -> usize {
    match side {
        Side::Own => 0,
        Side::Opponent => 1,
    }
}

fn stationary(p: DVec2) -> Composed2d {
    // A trajectory from rest to the same point: stays at p.
    let l = Limits {
        vmax: 1.0,
        amax: 1.0,
    };
    let t = Traj2d::new(p, DVec2::ZERO, p, l).unwrap_or_else(|_| {
        Traj2d::new(DVec2::ZERO, DVec2::ZERO, DVec2::ZERO, l).expect("finite zero trajectory")
    });
    Composed2d::single(t)
}

/// Which pairs `(i, j)` (at `i * n + j`, `i < j`) of robots overlap at the start: these
/// overlaps are not contacts (only scenarios with `allow_start_overlap` have any).
fn start_overlaps(bodies: &[BodyState]) -> Vec<bool> {
    let n = bodies.len();
    let mut c = vec![false; n * n];
    for i in 0..n {
        for j in (i + 1)..n {
            c[i * n + j] = (bodies[i].pos - bodies[j].pos).length() < 2.0 * ROBOT_RADIUS;
        }
    }
    c
}

impl Sim {
    /// A simulation of `scenario` (validated by the caller) whose noise comes from `seed`.
    pub fn new(scenario: &Scenario, config: SimConfig, seed: u64) -> Sim {
        let bodies: Vec<BodyState> = scenario
            .robots
            .iter()
            .map(|r| BodyState {
                id: r.id,
                side: r.side,
                pos: r.start,
                vel: r.start_vel,
                planned: r.is_planned(),
            })
            .collect();
        let controllers: Vec<Controller> = scenario
            .robots
            .iter()
            .enumerate()
            .filter_map(|(i, r)| match r.motion {
                Motion::Planned { dest, limits } => Some(Controller {
                    body: i,
                    dest,
                    limits,
                    exec: stationary(r.start),
                    exec_t: 0.0,
                    reached_at: None,
                    has_plan: false,
                    intermediate: None,
                    switches: 0,
                }),
                Motion::ConstantVelocity => None,
            })
            .collect();
        let ball = scenario
            .ball
            .map(|b| (config.ball_model.trajectory(b.pos, b.vel), 0.0));
        let n = bodies.len();
        let paths = controllers
            .iter()
            .map(|c| vec![bodies[c.body].pos])
            .collect();
        let contact = start_overlaps(&bodies);
        let mut model = config.team;
        model.defense_areas &= scenario.defense_areas;
        let team_planner = |side| {
            TeamPlanner::new(team_of(side), model)
                .unwrap_or_else(|e| panic!("the simulator's team model is invalid: {e}"))
        };
        Sim {
            teams: [team_planner(Side::Own), team_planner(Side::Opponent)],
            snapshot: WorldSnapshot::new(0.0, scenario.field),
            requests: Vec::with_capacity(controllers.len()),
            scenario: scenario.clone(),
            config,
            rng: ChaCha8Rng::seed_from_u64(seed),
            bodies,
            controllers,
            ball,
            t: 0.0,
            tick: 0,
            contact,
            inside_s: vec![0.0; n],
            min_gap: vec![f64::INFINITY; n],
            in_defense: vec![false; n],
            outside: vec![false; n],
            calls: CallStats::default(),
            events: Events::default(),
            paths,
            tick_plans: Vec::with_capacity(n),
            tick_events: Vec::new(),
        }
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.t
    }

    /// The robots now.
    pub fn bodies(&self) -> &[BodyState] {
        &self.bodies
    }

    /// The scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The ball position now (m).
    pub fn ball_pos(&self) -> Option<DVec2> {
        self.ball.map(|(b, t)| b.position(t))
    }

    /// The ball's trajectory from now on.
    pub fn ball_trajectory(&self) -> Option<BallTrajectory> {
        self.ball.map(|(b, t)| {
            self.config
                .ball_model
                .trajectory(b.position(t), b.velocity(t))
        })
    }

    /// The current view for traces.
    pub fn view(&self) -> TickView<'_> {
        TickView {
            t: self.t,
            robots: &self.bodies,
            ball: self.ball_pos(),
            plans: &self.tick_plans,
            events: &self.tick_events,
        }
    }

    /// Sends the planner-controlled robot `id` of team `side` to `dest` (m) from the next tick
    /// on (for decision making on top of the simulator); it counts as not reached until it
    /// reaches the new destination. `false` when there is no such robot.
    pub fn set_destination(&mut self, side: Side, id: u32, dest: DVec2) -> bool {
        let bodies = &self.bodies;
        match self
            .controllers
            .iter_mut()
            .find(|c| bodies[c.body].side == side && bodies[c.body].id == id)
        {
            Some(c) => {
                c.dest = dest;
                c.reached_at = None;
                true
            }
            None => false,
        }
    }

    /// The event counts so far (contacts, bot crashes, defense area entries, field exits).
    pub fn events(&self) -> Events {
        self.events
    }

    /// Whether every planner-controlled robot has reached.
    pub fn all_reached(&self) -> bool {
        self.controllers.iter().all(|c| c.reached_at.is_some())
    }

    /// Whether the run is over: all reached or the time limit passed.
    pub fn finished(&self) -> bool {
        self.all_reached() || self.t >= self.scenario.time_limit_s - 1e-9
    }

    /// What the team `side` sees now, into `self.snapshot`: every robot and the ball as
    /// they are, except that the side's planner-controlled robots see themselves with the
    /// configured measurement noise (drawn in controller order).
    fn fill_snapshot(&mut self, side: Side) {
        let snap = &mut self.snapshot;
        snap.clear(self.t);
        snap.field = self.scenario.field;
        snap.robots
            .extend(self.bodies.iter().map(|b| RobotSnapshot {
                team: team_of(b.side),
                id: b.id,
                pos: b.pos,
                vel: b.vel,
                orientation: 0.0,
                angular_vel: 0.0,
            }));
        snap.ball = self.ball.map(|(b, t)| BallSnapshot {
            pos: b.position(t),
            vel: b.velocity(t),
        });
        if let Some(n) = self.config.noise {
            for c in self
                .controllers
                .iter()
                .filter(|c| self.bodies[c.body].side == side)
            {
                let r = &mut snap.robots[c.body];
                let rng = &mut self.rng;
                r.pos += DVec2::new(standard_normal(rng), standard_normal(rng)) * n.pos_sigma;
                r.vel += DVec2::new(standard_normal(rng), standard_normal(rng)) * n.vel_sigma;
            }
        }
    }

    /// The side's requests into `self.requests`, and what each of its robots drives.
    fn fill_requests(&mut self, side: Side, debug_index: Option<usize>) {
        self.requests.clear();
        let team = &mut self.teams[side_index(side)];
        for (k, c) in self.controllers.iter().enumerate() {
            let b = &self.bodies[c.body];
            if b.side != side {
                continue;
            }
            team.set_driving(b.id, c.exec, c.exec_t);
            let req = MoveRequest::new(b.id, c.dest)
                .with_limits(c.limits)
                .with_debug(debug_index == Some(k));
            self.requests.push(req);
        }
    }

    /// One planning call of controller `k` against the current world with the debug record
    /// on, without changing the simulation (the team's planners are cloned). For pictures.
    pub fn debug_plan(
        &self,
        planned_index: usize,
    ) -> Option<(PlanResult, Vec<DebugCandidate>, ObstacleSet)> {
        let c = self.controllers.get(planned_index)?;
        let side = self.bodies[c.body].side;
        let id = self.bodies[c.body].id;
        let mut sim = self.clone();
        sim.config.noise = None;
        sim.fill_snapshot(side);
        sim.fill_requests(side, Some(planned_index));
        let team = &mut sim.teams[side_index(side)];
        let plans = team.plan(&sim.snapshot, &sim.requests);
        let result = plans.iter().find(|p| p.id == id)?.result.clone().ok()?;
        let debug = team.planner(id)?.debug_candidates().to_vec();
        let [own, opponent] = sim.teams;
        let team = if side == Side::Own { own } else { opponent };
        Some((result, debug, team.into_obstacles()))
    }

    /// Advances one tick.
    pub fn step(&mut self) {
        let dt = self.config.dt;
        // 1. Every team plans, all its robots in parallel, against one snapshot of the world.
        let mut outcomes: Vec<(usize, RobotPlan)> = Vec::with_capacity(self.controllers.len());
        for side in [Side::Own, Side::Opponent] {
            if !self
                .controllers
                .iter()
                .any(|c| self.bodies[c.body].side == side)
            {
                continue;
            }
            self.fill_snapshot(side);
            self.fill_requests(side, None);
            let plans = self.teams[side_index(side)].plan(&self.snapshot, &self.requests);
            let ks = (0..self.controllers.len())
                .filter(|&k| self.bodies[self.controllers[k].body].side == side);
            outcomes.extend(ks.zip(plans.iter().cloned()));
        }
        // 2. Planner-controlled robots follow their trajectories.
        let apply_safety = self.config.apply_safety;
        self.tick_plans.clear();
        for (k, plan) in outcomes {
            let c = &mut self.controllers[k];
            self.calls.planning_ms.push(plan.clock_ms);
            self.calls.planning_cpu_ms.push(plan.cpu_ms);
            match plan.result {
                Ok(r) => {
                    self.calls
                        .trajectories
                        .push(r.counters.trajectories_generated);
                    // A waived slow-down (less safe than the plan, see
                    // `TeamModel::check_slow_down`) still counts as the planner's verdict.
                    match r.safety {
                        _ if plan.slow_down_waived => self.calls.reduce_speed += 1,
                        Safety::ReduceSpeed { .. } => self.calls.reduce_speed += 1,
                        Safety::EmergencyBrake { .. } => self.calls.emergency_brakes += 1,
                        _ => {}
                    }
                    if r.state_reset {
                        self.calls.state_resets += 1;
                    }
                    self.tick_plans.push(TickPlan {
                        body: c.body,
                        dest: c.dest,
                        intermediate_destination: r.intermediate_destination,
                        trajectory: r.trajectory,
                        safety: r.safety,
                        planning_ms: plan.clock_ms,
                    });
                    if c.has_plan && c.intermediate != r.intermediate_destination {
                        c.switches += 1;
                    }
                    c.intermediate = r.intermediate_destination;
                    let b = &mut self.bodies[c.body];
                    if self.config.execution_delay && c.has_plan {
                        // The command reaches the robot a tick late: this tick it still
                        // follows the previous one; the new one from the next tick on,
                        // from where the robot then really is.
                        let s = c.exec.state(c.exec_t + dt);
                        b.pos = s.pos;
                        b.vel = s.vel;
                        c.exec = command(&r, b.pos, b.vel, c.limits, apply_safety);
                        c.exec_t = 0.0;
                    } else {
                        c.exec = command(&r, b.pos, b.vel, c.limits, apply_safety);
                        let s = c.exec.state(dt);
                        b.pos = s.pos;
                        b.vel = s.vel;
                        c.exec_t = dt;
                    }
                    c.has_plan = true;
                }
                Err(_) => {
                    self.calls.trajectories.push(0);
                    self.calls.errors += 1;
                    let s = c.exec.state(c.exec_t + dt);
                    c.exec_t += dt;
                    let b = &mut self.bodies[c.body];
                    b.pos = s.pos;
                    b.vel = s.vel;
                }
            }
        }
        // 3. Robots without a planner.
        let play = self.scenario.field.playing_area().grown(-ROBOT_RADIUS);
        for b in self.bodies.iter_mut().filter(|b| !b.planned) {
            if b.vel == DVec2::ZERO {
                continue;
            }
            b.pos += b.vel * dt;
            // Bounce off the field lines (reflect position and velocity).
            if b.pos.x < play.min.x {
                b.pos.x = 2.0 * play.min.x - b.pos.x;
                b.vel.x = b.vel.x.abs();
            } else if b.pos.x > play.max.x {
                b.pos.x = 2.0 * play.max.x - b.pos.x;
                b.vel.x = -b.vel.x.abs();
            }
            if b.pos.y < play.min.y {
                b.pos.y = 2.0 * play.min.y - b.pos.y;
                b.vel.y = b.vel.y.abs();
            } else if b.pos.y > play.max.y {
                b.pos.y = 2.0 * play.max.y - b.pos.y;
                b.vel.y = -b.vel.y.abs();
            }
            b.pos = b.pos.clamp(play.min, play.max);
        }
        // 4. The ball; it stops at the boundary wall.
        if let Some((traj, t)) = &mut self.ball {
            *t += dt;
            let wall = self.scenario.field.boundary();
            let p = traj.position(*t);
            if !wall.contains(p) {
                *traj = self
                    .config
                    .ball_model
                    .trajectory(wall.clamp(p), DVec2::ZERO);
                *t = 0.0;
            }
        }
        // Rounded to 1 ns so that times read as the tick they are (5.1, not 5.1000000000000005).
        self.t = ((self.tick + 1) as f64 * dt * 1e9).round() / 1e9;
        self.tick += 1;
        // 5. Events and reaching.
        self.detect_events(dt);
        for (k, c) in self.controllers.iter_mut().enumerate() {
            let b = &self.bodies[c.body];
            self.paths[k].push(b.pos);
            if c.reached_at.is_none()
                && (b.pos - c.dest).length() < REACH_DISTANCE
                && b.vel.length() < REACH_SPEED
            {
                c.reached_at = Some(self.t);
            }
        }
    }

    fn detect_events(&mut self, dt: f64) {
        let n = self.bodies.len();
        self.tick_events.clear();
        for i in 0..n {
            for j in (i + 1)..n {
                let (a, b) = (&self.bodies[i], &self.bodies[j]);
                if !(a.planned || b.planned) {
                    continue;
                }
                let gap = (a.pos - b.pos).length() - 2.0 * ROBOT_RADIUS;
                let overlap = gap < 0.0;
                for k in [i, j] {
                    self.min_gap[k] = self.min_gap[k].min(gap);
                }
                let was = self.contact[i * n + j];
                if overlap && !was {
                    self.events.contacts += 1;
                    let crash = (a.vel - b.vel).length() > CRASH_SPEED;
                    if crash {
                        self.events.bot_crashes += 1;
                    }
                    self.tick_events.push(TickEvent {
                        bodies: (i, j),
                        pos: 0.5 * (a.pos + b.pos),
                        crash,
                    });
                }
                self.contact[i * n + j] = overlap;
                if overlap {
                    for k in [i, j] {
                        if self.bodies[k].planned {
                            self.inside_s[k] += dt;
                        }
                    }
                }
            }
        }
        let play = self.scenario.field.playing_area();
        for (i, b) in self.bodies.iter().enumerate() {
            if !b.planned {
                continue;
            }
            let out = !play.contains(b.pos);
            if out && !self.outside[i] {
                self.events.field_exits += 1;
            }
            self.outside[i] = out;
        }
        if self.scenario.defense_areas {
            let das = [
                self.scenario.field.own_defense_area(),
                self.scenario.field.opponent_defense_area(),
            ];
            for (i, b) in self.bodies.iter().enumerate() {
                if !b.planned {
                    continue;
                }
                let inside = das
                    .iter()
                    .any(|da| da.signed_distance(b.pos) < ROBOT_RADIUS);
                if inside && !self.in_defense[i] {
                    self.events.defense_area_entries += 1;
                }
                self.in_defense[i] = inside;
            }
        }
    }

    /// Runs to the end, calling `on_tick` with the start and after every tick.
    pub fn run(mut self, mut on_tick: impl FnMut(&TickView<'_>)) -> RunResult {
        on_tick(&self.view());
        while !self.finished() {
            self.step();
            on_tick(&self.view());
        }
        self.result()
    }

    /// The result so far.
    pub fn result(&self) -> RunResult {
        RunResult {
            reach_times: self.controllers.iter().map(|c| c.reached_at).collect(),
            final_distance: self
                .controllers
                .iter()
                .map(|c| (self.bodies[c.body].pos - c.dest).length())
                .collect(),
            paths: self.paths.clone(),
            dests: self.controllers.iter().map(|c| c.dest).collect(),
            time_inside: self
                .controllers
                .iter()
                .map(|c| self.inside_s[c.body])
                .collect(),
            intermediate_switches: self.controllers.iter().map(|c| c.switches).collect(),
            min_clearance: self
                .controllers
                .iter()
                .map(|c| self.min_gap[c.body])
                .collect(),
            end_time: self.t,
            calls: self.calls.clone(),
            events: self.events,
        }
    }
}

/// The trajectory a robot at `pos` (m) with `vel` (m/s) executes for a plan: the planned
/// trajectory itself when it starts there (the noise-free case, executed exactly as the
/// paper assumes); otherwise, when the planner started from a measured or assumed state that
/// differs from the true one, the same plan (intermediate destination, switch time,
/// destination) generated from the true state, as the robot's own trajectory generation
/// would do. The robot's motion thus never jumps.
pub fn executable(plan: &PlanResult, pos: DVec2, vel: DVec2, limits: Limits) -> Composed2d {
    const SAME: f64 = 1e-6;
    if (plan.start_pos - pos).length() < SAME && (plan.start_vel - vel).length() < SAME {
        return plan.trajectory;
    }
    plan.regenerate(pos, vel, limits).unwrap_or(plan.trajectory)
}

/// What the robot executes for a plan: [`executable`], and with `apply_safety` the safety
/// verdict on top, along the same path ([`PlanResult::with_verdict`]): a reduced velocity
/// limit drives it slower, an emergency brake stops on it at full deceleration.
pub fn command(
    plan: &PlanResult,
    pos: DVec2,
    vel: DVec2,
    limits: Limits,
    apply_safety: bool,
) -> Composed2d {
    let traj = executable(plan, pos, vel, limits);
    if apply_safety {
        plan.with_verdict(traj, limits)
    } else {
        traj
    }
}

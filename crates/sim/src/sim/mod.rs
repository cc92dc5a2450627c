//! The simulator: 100 Hz ticks; planner-controlled robots follow the trajectory planned in
//! their tick (exactly, as the paper assumes; with measurement noise the planner may start
//! from a wrong state, and the robot then drives the same plan from where it really is, see
//! [`executable`]; optionally one tick late); other robots rest or move with constant
//! velocity, bouncing off the field lines; the ball moves on the two-phase model. Contacts,
//! bot crashes, defense area entries and reaching are detected every tick; planning time is
//! measured around each planning call alone, with a monotonic clock.

mod events;
mod execute;
mod types;

use execute::stationary;
pub use execute::{command, executable};
pub use types::*;

use crate::contact::ContactState;
use crate::scenario::{Motion, Scenario, Side};
use glam::DVec2;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use sslplan_planner::team::{MoveRequest, RobotPlan, TeamPlanner};
use sslplan_planner::{DebugCandidate, ObstacleSet, PlanResult, Safety};
use sslplan_world::noise::standard_normal;
use sslplan_world::{
    BallSnapshot, BallTrajectory, RobotSnapshot, Team, WorldSnapshot, ROBOT_RADIUS,
};

/// A robot has reached its destination within this distance (m) ...
pub const REACH_DISTANCE: f64 = 0.05;
/// ... at a speed below this (m/s).
pub const REACH_SPEED: f64 = 0.1;
pub use crate::contact::CRASH_SPEED;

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
    contact: ContactState,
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
        let contact = ContactState::new(bodies.iter().map(|b| b.pos));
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
            obstacles: Some(self.teams[side_index(Side::Own)].obstacles()),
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
                    self.calls.grid_cells.push(r.counters.grid_cells_expanded);
                    self.calls.trajectory_cap_hits += r.counters.work_cap_hit as u32;
                    self.calls.grid_cap_hits += r.counters.grid_cap_hit as u32;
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
            (b.pos, b.vel) = crate::world::bounce_step(b.pos, b.vel, play, dt);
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

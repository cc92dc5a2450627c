//! One control cycle of a team (design paper, sections 2.2 and 2.6): obstacles from the
//! filtered world, a MoveTo skill per robot on the path planner (all robots in parallel),
//! each robot's velocity command from its trajectory as the robot's own trajectory follower
//! would produce it, the planner's safety verdict applied, and the referee's game state
//! ([`game::RefereeContext`]: HALT, STOP, ball placement, kick-off, free kick, penalty kick,
//! breaks) as the team planner's constraints.
//!
//! Pure logic: no sockets, no clocks. [`crate::runner`] feeds it from the network.

use crate::filter::WorldState;
use crate::wire::{Motion, RefCommand, RefereeState, RobotCmd};
pub use game::RefereeContext;
use glam::DVec2;
use sslplan_planner::team::{MoveRequest, RobotPlan, TeamModel, TeamPlanner};
use sslplan_planner::Safety;
use sslplan_trajectory::wrap_angle;
use sslplan_world::{
    BallSnapshot, Field, GameState, RobotId, RobotSnapshot, RobotSpec, Team, WorldSnapshot,
};
use std::collections::BTreeMap;

/// Where a robot should go (SI).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Target {
    /// Destination x (m).
    pub x: f64,
    /// Destination y (m).
    pub y: f64,
    /// Orientation at the destination (rad). Default 0.
    #[serde(default)]
    pub orientation: f64,
}

impl Target {
    /// The destination (m).
    pub fn pos(&self) -> DVec2 {
        DVec2::new(self.x, self.y)
    }
}

/// Where the `rows` demo sends a team: the row's x (m), on the far side of the center line
/// from `centroid`, the team's current centroid (m), so that two teams cross whatever their
/// start positions (grSim's kick-off formation, the ER-Force simulator's touch line). A
/// centroid within 0.1 m of the center line, or none, sends blue to +x and yellow to -x.
/// When `opponents` (their centroid) stand on the same half, yellow's row is 0.6 m
/// further out so that the two rows do not coincide.
pub fn rows_x(team: Team, centroid: Option<DVec2>, opponents: Option<DVec2>) -> f64 {
    let side = |c: Option<DVec2>, default: f64| match c {
        Some(c) if c.x.abs() > 0.1 && c.x.is_finite() => -c.x.signum(),
        _ => default,
    };
    let default = |t: Team| if t == Team::Blue { 1.0 } else { -1.0 };
    let ours = side(centroid, default(team));
    let theirs = side(opponents, default(team.opponent()));
    let depth = if ours == theirs && team == Team::Yellow {
        1.6
    } else {
        1.0
    };
    ours * depth
}

/// The `rows` demo: the robots `ids` line up in a row across the field at `x` (m, from
/// [`rows_x`]), facing away from where they came from.
pub fn rows_targets(x: f64, field: &Field, ids: &[RobotId]) -> BTreeMap<RobotId, Target> {
    let n = ids.len().max(1) as f64;
    let spacing = ((field.width - 1.0) / n).min(0.6);
    let orientation = if x >= 0.0 { 0.0 } else { std::f64::consts::PI };
    ids.iter()
        .enumerate()
        .map(|(k, &id)| {
            let y = (k as f64 - (n - 1.0) / 2.0) * spacing;
            (id, Target { x, y, orientation })
        })
        .collect()
}

/// Parses a targets file: a JSON object from robot id to `{"x": m, "y": m, "orientation":
/// rad}`. Every value must be finite.
pub fn parse_targets(json: &str) -> Result<BTreeMap<RobotId, Target>, String> {
    let raw: BTreeMap<String, Target> =
        serde_json::from_str(json).map_err(|e| format!("targets JSON: {e}"))?;
    let mut out = BTreeMap::new();
    for (k, t) in raw {
        let id: RobotId = k
            .trim()
            .parse()
            .map_err(|_| format!("targets: key '{k}' is not a robot id"))?;
        if id > crate::wire::MAX_ROBOT_ID {
            return Err(format!("targets: robot id {id} out of range 0..=15"));
        }
        if !(t.x.is_finite() && t.y.is_finite() && t.orientation.is_finite()) {
            return Err(format!("targets: robot {id} has a non-finite value"));
        }
        out.insert(id, t);
    }
    Ok(out)
}

/// The team model the control loop plans with, made from `model`: the loop plans on a world
/// predicted over its latency, so it also brakes for near misses of moving opponents
/// ([`sslplan_planner::PlannerParams::moving_brake_clearance`] set to
/// [`sslplan_planner::MOVING_BRAKE_CLEARANCE_LIVE`]); everything else as given.
pub fn live_team_model(mut model: TeamModel) -> TeamModel {
    model.planner.moving_brake_clearance = sslplan_planner::MOVING_BRAKE_CLEARANCE_LIVE;
    model
}

/// Parameters of the control cycle (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlParams {
    /// How the team turns the filtered world into obstacles and limits: the one team model
    /// of the simulator and the benchmarks ([`TeamModel::default`]); its `limits` and
    /// `rot_limits` are the robots'.
    pub team: TeamModel,
    /// Look-ahead of the trajectory follower (s): the velocity sent is the trajectory's at
    /// this time, to make up for transport delay and the robot's reaction.
    pub lookahead: f64,
    /// Position gain of the follower (1/s) on the gap between the plan's start and the
    /// measured position.
    pub position_gain: f64,
    /// Orientation gain (1/s).
    pub orientation_gain: f64,
    /// Distance (m) and speed (m/s) under which a robot counts as arrived.
    pub arrive_distance: f64,
    /// See `arrive_distance`.
    pub arrive_speed: f64,
    /// Plan the robots in parallel (rayon); off: one after the other on the loop thread.
    pub parallel: bool,
    /// A robot whose plan has run to its end at rest and that is measured within this (m)
    /// of its destination settles there ([`settle`]); 0 turns settling off.
    pub settle_distance: f64,
    /// Deadband (m) of the position correction of a settled robot: the jitter of the
    /// filtered position at rest, which it does not act on.
    pub settle_deadband: f64,
    /// A settled robot measured further than this (m) from its hold position is planned from
    /// the measurement again.
    pub settle_release: f64,
    /// Command latency (s): from sending a command to the robot driving it (radio, the
    /// robot's own velocity loop). The team planner's snapshot is predicted to `now` plus
    /// this, our robots by the commands already sent ([`predict`]), the others at constant
    /// velocity. Calibrate with [`crate::filter::FilterParams::vision_delay`] (README,
    /// "Latency"); default 20 ms, the response lag of the `realistic` profile.
    pub command_delay: f64,
    /// Acceleration (m/s^2) at which a robot's drive reaches a new command velocity, for the
    /// prediction of our robots over the latency ([`predict`]): a braking robot slides on.
    /// Default 6 m/s^2, the simulator's robots ([`sslplan_sim::dynamics::RobotDynamics`]'s
    /// default `acc_max`); infinite: at once, not positive: the same. Calibrate it like the
    /// delays: time a robot's stop from full speed.
    pub drive_acc: f64,
}

impl Default for ControlParams {
    fn default() -> Self {
        let spec = RobotSpec::V2019;
        let mut team = live_team_model(TeamModel::default());
        team.limits = spec.limits;
        ControlParams {
            team,
            lookahead: 0.03,
            position_gain: 2.0,
            orientation_gain: 2.0,
            arrive_distance: 0.05,
            arrive_speed: 0.25,
            parallel: true,
            settle_distance: 0.03,
            settle_deadband: 0.003,
            settle_release: 0.1,
            command_delay: 0.02,
            drive_acc: sslplan_sim::dynamics::RobotDynamics::default().acc_max,
        }
    }
}

/// Counters of the controller.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub struct ControlStats {
    /// Cycles run.
    pub cycles: u64,
    /// Planner errors (the robot was stopped that cycle).
    pub plan_errors: u64,
    /// Cycles with a reduced-speed verdict, summed over robots.
    pub reduced_speed: u64,
    /// Emergency brakes, summed over robots.
    pub emergency_brakes: u64,
}

/// Why every robot is stopped this cycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Override {
    /// Normal play.
    None,
    /// The referee says HALT.
    Halt,
    /// No vision for too long.
    VisionTimeout,
}

/// What the planner's verdict on one robot's plan was this cycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// Drive the plan.
    Free,
    /// Drive it slower.
    ReducedSpeed,
    /// Brake now.
    EmergencyBrake,
    /// No plan (planner error): the robot is told to stop.
    Error,
}

/// The team's control state across cycles.
#[derive(Debug)]
pub struct Controller {
    team: Team,
    field: Field,
    params: ControlParams,
    targets: BTreeMap<RobotId, Target>,
    planner: TeamPlanner,
    snapshot: WorldSnapshot,
    requests: Vec<MoveRequest>,
    stats: ControlStats,
    referee: RefereeContext,
    settling: settle::Settling,
    sent: predict::CommandHistory,
}

impl Controller {
    /// A controller of `team` on `field` driving the robots in `targets`. An invalid team
    /// model in `params` falls back to the default one.
    pub fn new(
        team: Team,
        field: Field,
        params: ControlParams,
        targets: BTreeMap<RobotId, Target>,
    ) -> Self {
        let mut planner = TeamPlanner::new(team, params.team).unwrap_or_else(|_| {
            TeamPlanner::new(team, TeamModel::default()).expect("the default model is valid")
        });
        planner.set_parallel(params.parallel);
        Controller {
            team,
            field,
            params,
            targets,
            planner,
            snapshot: WorldSnapshot::new(0.0, field),
            requests: Vec::with_capacity(16),
            stats: ControlStats::default(),
            referee: RefereeContext::default(),
            settling: settle::Settling::default(),
            sent: predict::CommandHistory::default(),
        }
    }

    /// Takes in a decoded referee message: its stage, designated position, side and
    /// goalkeeper ids shape the game state of the following cycles (the command itself is
    /// the cycle's `referee` argument). Without any, only HALT and STOP constrain.
    pub fn set_referee(&mut self, state: &RefereeState) {
        self.referee.update(state);
    }

    /// The game state of the last cycle.
    pub fn game_state(&self) -> GameState {
        self.snapshot.game
    }

    /// Counters.
    pub fn stats(&self) -> ControlStats {
        self.stats
    }

    /// The team.
    pub fn team(&self) -> Team {
        self.team
    }

    /// The targets.
    pub fn targets(&self) -> &BTreeMap<RobotId, Target> {
        &self.targets
    }

    /// The team planner (its last call's obstacles and plans).
    pub fn team_planner(&self) -> &TeamPlanner {
        &self.planner
    }

    /// Replaces the field (when vision reports its geometry).
    pub fn set_field(&mut self, field: Field) {
        self.field = field;
    }

    /// Replaces the targets (robots without one are stopped).
    pub fn set_targets(&mut self, targets: BTreeMap<RobotId, Target>) {
        self.targets = targets;
        self.settling.clear();
    }

    /// Where robot `id` is held after settling at its destination (m), if it is.
    pub fn settled_at(&self, id: RobotId) -> Option<DVec2> {
        self.settling.hold(id)
    }

    /// Whether robot `id` is at its target in `world`.
    pub fn arrived(&self, world: &WorldState, id: RobotId) -> bool {
        match (self.targets.get(&id), world.robot(self.team, id)) {
            (Some(t), Some(r)) => {
                (r.pos - t.pos()).length() <= self.params.arrive_distance
                    && r.vel.length() <= self.params.arrive_speed
            }
            _ => false,
        }
    }

    /// The time (s) a command sent at `now` takes effect: the time of the team planner's
    /// snapshot ([`ControlParams::command_delay`]).
    pub fn effect_time(&self, now: f64) -> f64 {
        now + self.params.command_delay.max(0.0)
    }

    /// Advances our robots in `world` (the filter's, predicted at constant velocity to
    /// [`Controller::effect_time`]) by the commands sent to them since their capture, each
    /// reached at [`ControlParams::drive_acc`], for a cycle at `now` (s) ([`predict`]).
    pub fn compensate(&self, world: &mut WorldState, now: f64) {
        let delay = self.params.command_delay.max(0.0);
        let time = world.time;
        for r in world.robots.iter_mut().filter(|r| r.team == self.team) {
            self.sent
                .predict(r, time, now, (delay, self.params.drive_acc));
        }
    }

    /// The filtered world as the team planner's snapshot at `time` (s).
    fn fill_snapshot(&mut self, world: &WorldState, time: f64, referee: RefCommand) {
        let s = &mut self.snapshot;
        s.clear(time);
        s.field = self.field;
        s.robots.extend(world.robots.iter().map(|r| RobotSnapshot {
            team: r.team,
            id: r.id,
            pos: r.pos,
            vel: r.vel,
            orientation: r.orientation,
            angular_vel: r.angular_vel,
        }));
        s.ball = world.ball.map(|b| BallSnapshot {
            pos: b.pos,
            vel: b.vel,
        });
        s.game = self.referee.game_state(referee, s.ball.map(|b| b.pos));
        s.blue_on_positive_half = self.referee.blue_on_positive_half();
        s.blue_goalkeeper = self.referee.goalkeeper(Team::Blue);
        s.yellow_goalkeeper = self.referee.goalkeeper(Team::Yellow);
    }

    /// Runs one cycle at time `now` (s, the vision clock) on `world` (predicted to
    /// [`Controller::effect_time`], see [`Controller::compensate`]) and writes one command
    /// per controlled robot that is visible into `out` (cleared first). Robots not seen get
    /// no command (the simulator's watchdog stops them), except under an [`Override`], where
    /// every controlled robot is told to stop.
    pub fn cycle(
        &mut self,
        world: &WorldState,
        now: f64,
        referee: RefCommand,
        stop_all: Override,
        out: &mut Vec<RobotCmd>,
    ) {
        out.clear();
        self.stats.cycles += 1;
        if stop_all != Override::None {
            // Every robot we drive, seen or not, gets a stop command.
            self.planner.reset();
            self.settling.clear();
            for &id in self.targets.keys() {
                let stop = predict::Sent {
                    t: now,
                    ..Default::default()
                };
                self.sent.record(id, stop);
            }
            out.extend(
                self.targets
                    .keys()
                    .map(|&id| RobotCmd::moving(id, Motion::STOP)),
            );
            return;
        }
        let previous_game = self.snapshot.game;
        self.fill_snapshot(world, self.effect_time(now), referee);
        if self.snapshot.game != previous_game {
            // New rules, new zones: every robot is planned from its measurement again.
            self.settling.clear();
        }
        // Settled robots are planned from where they are held, at rest.
        for r in self
            .snapshot
            .robots
            .iter_mut()
            .filter(|r| r.team == self.team)
        {
            if let Some(h) = self.settling.hold(r.id) {
                r.pos = h;
                r.vel = DVec2::ZERO;
            }
        }
        self.requests.clear();
        for (&id, t) in &self.targets {
            if world.robot(self.team, id).is_some() {
                let req = MoveRequest::new(id, t.pos()).with_orientation(t.orientation);
                self.requests.push(req);
            }
        }
        let plans = self.planner.plan(&self.snapshot, &self.requests);
        for (plan, req) in plans.iter().zip(&self.requests) {
            let Some(r) = world.robot(self.team, req.id) else {
                continue;
            };
            let deadband = match self.settling.hold(req.id) {
                Some(_) => self.params.settle_deadband,
                None => 0.0,
            };
            let heading = (r.orientation, r.angular_vel);
            let (cmd, verdict, (vel, angular)) =
                follow(&self.params, plan, r.pos, heading, deadband);
            self.sent.record(
                req.id,
                predict::Sent {
                    t: now,
                    vel,
                    angular,
                },
            );
            if self.params.settle_distance > 0.0 {
                self.settling.update(&self.params, plan, r.pos);
            }
            match verdict {
                Verdict::ReducedSpeed => self.stats.reduced_speed += 1,
                Verdict::EmergencyBrake => self.stats.emergency_brakes += 1,
                Verdict::Error => self.stats.plan_errors += 1,
                Verdict::Free => {}
            }
            out.push(cmd);
        }
    }
}

/// Turns one robot's plan into a velocity command as the robot's on-board trajectory
/// follower would: feed-forward velocity at the look-ahead plus a position correction
/// towards the plan's start (less `deadband`, m), the safety verdict applied, orientation
/// by its own trajectory. No plan (an error, HALT): the stop command. Also returns the
/// command's velocity in the field frame and its angular velocity.
fn follow(
    p: &ControlParams,
    plan: &RobotPlan,
    measured: DVec2,
    (orientation, angular_vel): (f64, f64),
    deadband: f64,
) -> (RobotCmd, Verdict, (DVec2, f64)) {
    let stop = (
        RobotCmd::moving(plan.id, Motion::STOP),
        Verdict::Error,
        (DVec2::ZERO, 0.0),
    );
    let Ok(res) = &plan.result else {
        return stop;
    };
    let la = p.lookahead;
    let gap = settle::deadband(res.start_pos - measured, deadband);
    let mut vel = res.trajectory.velocity(la) + p.position_gain * gap;
    let mut verdict = Verdict::Free;
    match res.safety {
        Safety::ReduceSpeed { vmax, .. } => {
            vel = vel.clamp_length_max(vmax.max(0.0));
            verdict = Verdict::ReducedSpeed;
        }
        Safety::EmergencyBrake { .. } => {
            vel = DVec2::ZERO;
            verdict = Verdict::EmergencyBrake;
        }
        _ => {}
    }
    let vmax = p.team.limits.vmax.max(0.0);
    let vel = vel.clamp_length_max(vmax);
    let rot = p.team.rot_limits;
    let angular = match &plan.orientation {
        Some(o) => o.velocity(la) + p.orientation_gain * wrap_angle(o.position(0.0) - orientation),
        None => 0.0,
    };
    let angular = angular.clamp(-rot.vmax, rot.vmax);
    if !(vel.is_finite() && angular.is_finite()) {
        return stop;
    }
    // Local frame at the orientation the robot will have halfway through the look-ahead.
    let heading = orientation + angular_vel * la * 0.5;
    let local = DVec2::from_angle(-heading).rotate(vel);
    let cmd = RobotCmd::moving(
        plan.id,
        Motion::Local {
            forward: local.x,
            left: local.y,
            angular,
        },
    );
    (cmd, verdict, (vel, angular))
}

mod game;
pub mod predict;
#[cfg(test)]
mod rules_tests;
#[cfg(test)]
mod seam_tests;
pub mod settle;
#[cfg(test)]
mod tests;

//! One control cycle of a team (design paper, sections 2.2 and 2.6): obstacles from the
//! filtered world, a MoveTo skill per robot on the path planner (all robots in parallel),
//! each robot's velocity command from its trajectory as the robot's own trajectory follower
//! would produce it, the planner's safety verdict applied, and the referee's HALT and STOP.
//!
//! Pure logic: no sockets, no clocks. [`crate::runner`] feeds it from the network.

use crate::filter::WorldState;
use crate::wire::{Motion, RefCommand, RobotCmd};
use glam::DVec2;
use rayon::prelude::*;
use sslplan_planner::{
    BallObstacle, BallRestrictionObstacle, DefenseAreaObstacle, FieldBorderObstacle, ObstacleSet,
    OpponentObstacle, OwnRobotObstacle, PlanRequest, Planner, PlannerParams, Safety,
};
use sslplan_trajectory::{wrap_angle, Composed2d, Limits, TrajOrientation};
use sslplan_world::{BallModel, Field, RobotId, RobotSpec, Team};
use std::collections::BTreeMap;

/// Speed limit during STOP (m/s): the rules' 1.5 m/s with a small margin.
pub const STOP_SPEED: f64 = 1.4;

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

/// The `rows` demo: the robots of `team` line up in a row across the field on the other
/// side of the center line (blue at x = +1 m, yellow at x = -1 m), facing the opponent goal,
/// so that both teams cross each other when both play it. `ids` are the robots to place.
pub fn rows_targets(team: Team, field: &Field, ids: &[RobotId]) -> BTreeMap<RobotId, Target> {
    let n = ids.len().max(1) as f64;
    let spacing = ((field.width - 1.0) / n).min(0.6);
    let x = match team {
        Team::Blue => 1.0,
        Team::Yellow => -1.0,
    };
    let orientation = match team {
        Team::Blue => 0.0,
        Team::Yellow => std::f64::consts::PI,
    };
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

/// Parameters of the control cycle (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlParams {
    /// Translational limits for planning.
    pub limits: Limits,
    /// Rotational limits.
    pub rot_limits: Limits,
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
    /// Use the priority map (section 2.6): a robot neglects our planner-controlled robots of
    /// lower priority (robot id). Off (default): every robot avoids every other one; with it
    /// on, robots of one team crossing another team touched in our closed-loop tests.
    pub priority_map: bool,
    /// Margin (m) added to two robot radii around an opponent. Opponents are driven by
    /// someone else and seen through noisy, delayed vision: default 0.03.
    pub opponent_margin: f64,
    /// Acceleration of the opponents' motion model (m/s^2), default 1 (2 gave more crashes
    /// when both teams cross: the grown circles swallow the robot and hide the real one).
    pub opponent_acc: f64,
    /// Horizon of the opponents' motion model (s), default 0.5.
    pub opponent_horizon: f64,
    /// Constant margin (m) around our own robots' trajectories, default 0.03.
    pub own_margin: f64,
    /// Plan the robots in parallel (rayon); off: one after the other on the loop thread.
    pub parallel: bool,
    /// Planner parameters.
    pub planner: PlannerParams,
    /// Ball model for the ball obstacle.
    pub ball: BallModel,
}

impl Default for ControlParams {
    fn default() -> Self {
        let spec = RobotSpec::V2019;
        ControlParams {
            limits: spec.limits,
            rot_limits: Limits {
                vmax: 6.0,
                amax: 15.0,
            },
            lookahead: 0.03,
            position_gain: 2.0,
            orientation_gain: 2.0,
            arrive_distance: 0.05,
            arrive_speed: 0.25,
            priority_map: false,
            opponent_margin: 0.03,
            opponent_acc: 1.0,
            opponent_horizon: 0.5,
            own_margin: 0.03,
            parallel: true,
            planner: PlannerParams::default(),
            ball: BallModel::default(),
        }
    }
}

#[derive(Debug, Clone)]
struct RobotState {
    id: RobotId,
    planner: Planner,
    /// The last plan and the cycle time it was made at (s).
    plan: Option<(Composed2d, f64)>,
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

/// The team's control state across cycles.
#[derive(Debug)]
pub struct Controller {
    team: Team,
    field: Field,
    params: ControlParams,
    targets: BTreeMap<RobotId, Target>,
    robots: Vec<RobotState>,
    obstacles: ObstacleSet,
    stats: ControlStats,
}

impl Controller {
    /// A controller of `team` on `field` driving the robots in `targets`.
    pub fn new(
        team: Team,
        field: Field,
        params: ControlParams,
        targets: BTreeMap<RobotId, Target>,
    ) -> Self {
        let robots = targets
            .keys()
            .map(|&id| RobotState {
                id,
                planner: Planner::new(params.planner),
                plan: None,
            })
            .collect();
        Controller {
            team,
            field,
            params,
            targets,
            robots,
            obstacles: ObstacleSet::with_capacity(40),
            stats: ControlStats::default(),
        }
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

    /// Replaces the field (when vision reports its geometry).
    pub fn set_field(&mut self, field: Field) {
        self.field = field;
    }

    /// Replaces the targets (robots without one are stopped).
    pub fn set_targets(&mut self, targets: BTreeMap<RobotId, Target>) {
        for &id in targets.keys() {
            if !self.robots.iter().any(|r| r.id == id) {
                self.robots.push(RobotState {
                    id,
                    planner: Planner::new(self.params.planner),
                    plan: None,
                });
            }
        }
        self.targets = targets;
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

    fn build_obstacles(&mut self, world: &WorldState, now: f64, referee: RefCommand) {
        let o = &mut self.obstacles;
        o.clear();
        o.push(FieldBorderObstacle::new(self.field.playing_area(), 0.0));
        o.push(DefenseAreaObstacle::new(self.field.own_defense_area()));
        o.push(DefenseAreaObstacle::new(self.field.opponent_defense_area()));
        if let Some(b) = world.ball {
            if referee == RefCommand::Stop {
                o.push(BallRestrictionObstacle::new(
                    b.pos,
                    BallRestrictionObstacle::STOP_RADIUS,
                ));
            } else {
                o.push(BallObstacle::new(&self.params.ball, b.pos, b.vel));
            }
        }
        for r in &world.robots {
            if r.team != self.team {
                let mut ob = OpponentObstacle::new(r.pos, r.vel);
                ob.radius = 2.0 * sslplan_world::ROBOT_RADIUS + self.params.opponent_margin;
                ob.acc = self.params.opponent_acc;
                ob.horizon = self.params.opponent_horizon;
                o.push(ob);
                continue;
            }
            // Our robots: by their planned trajectory where we have one, else standing.
            let planned = self
                .robots
                .iter()
                .find(|s| s.id == r.id && self.targets.contains_key(&s.id))
                .and_then(|s| s.plan);
            match planned {
                Some((traj, t0)) => {
                    let mut ob = OwnRobotObstacle::new(r.id, traj, (now - t0).max(0.0));
                    ob.margin_base = self.params.own_margin;
                    o.push(if self.params.priority_map {
                        ob.with_priority(sslplan_planner::default_priority(r.id))
                    } else {
                        ob
                    })
                }
                None => {
                    let mut ob = OwnRobotObstacle::standing(r.id, r.pos);
                    ob.margin_base = self.params.own_margin;
                    o.push(ob)
                }
            }
        }
    }

    /// Runs one cycle at time `now` (s, the vision clock) on `world` and writes one command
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
            for s in &mut self.robots {
                s.plan = None;
                s.planner.reset();
                if self.targets.contains_key(&s.id) {
                    out.push(RobotCmd::moving(s.id, Motion::STOP));
                }
            }
            return;
        }
        self.build_obstacles(world, now, referee);
        let mut limits = self.params.limits;
        if referee == RefCommand::Stop {
            limits.vmax = limits.vmax.min(STOP_SPEED);
        }
        // One job per controlled and visible robot; each job owns its robot's planner, so
        // all robots plan in parallel against the shared obstacles.
        let obstacles = &self.obstacles;
        let targets = &self.targets;
        let params = self.params;
        let team = self.team;
        let mut jobs: Vec<Job<'_>> = self
            .robots
            .iter_mut()
            .filter_map(|s| {
                let t = targets.get(&s.id)?;
                let r = world.robot(team, s.id)?;
                let dest = if referee == RefCommand::Stop {
                    keep_off_ball(t.pos(), r.pos, world)
                } else {
                    t.pos()
                };
                Some(Job {
                    req: PlanRequest::new(s.id, r.pos, r.vel, dest, limits).at_time(now),
                    target_orientation: t.orientation,
                    orientation: (r.orientation, r.angular_vel),
                    measured: r.pos,
                    state: s,
                })
            })
            .collect();
        let plan_one = |j: &mut Job<'_>| {
            follow(
                &params,
                &mut j.state.planner,
                &j.req,
                obstacles,
                j.target_orientation,
                j.orientation,
                j.measured,
            )
        };
        let results: Vec<(RobotCmd, Option<Composed2d>, Verdict)> = if params.parallel {
            jobs.par_iter_mut().map(plan_one).collect()
        } else {
            jobs.iter_mut().map(plan_one).collect()
        };
        for (j, (cmd, plan, verdict)) in jobs.iter_mut().zip(results) {
            j.state.plan = plan.map(|p| (p, now));
            match verdict {
                Verdict::Free => {}
                Verdict::ReducedSpeed => self.stats.reduced_speed += 1,
                Verdict::EmergencyBrake => self.stats.emergency_brakes += 1,
                Verdict::PlanError => self.stats.plan_errors += 1,
            }
            out.push(cmd);
        }
    }
}

struct Job<'a> {
    state: &'a mut RobotState,
    req: PlanRequest,
    target_orientation: f64,
    orientation: (f64, f64),
    measured: DVec2,
}

/// During STOP, a destination closer than the rules' 0.5 m to the ball moves out of that
/// circle (with 5 cm to spare), away from the ball.
fn keep_off_ball(dest: DVec2, robot: DVec2, world: &WorldState) -> DVec2 {
    let Some(b) = world.ball else {
        return dest;
    };
    let keep = BallRestrictionObstacle::STOP_RADIUS + 0.05;
    let d = dest - b.pos;
    if d.length() >= keep {
        return dest;
    }
    let dir = d
        .try_normalize()
        .or((robot - b.pos).try_normalize())
        .unwrap_or(DVec2::NEG_X);
    b.pos + dir * keep
}

/// What became of one robot's plan this cycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Verdict {
    /// Followed as planned.
    Free,
    /// The planner's safety verdict capped the speed.
    ReducedSpeed,
    /// The planner's safety verdict braked the robot.
    EmergencyBrake,
    /// No plan (planner error or a non-finite command): the robot was stopped.
    PlanError,
}

/// Plans one robot and turns the plan into a velocity command as the robot's on-board
/// trajectory follower would: feed-forward velocity at the look-ahead plus a position
/// correction towards the plan's start, orientation by its own trajectory. Returns the
/// command, the plan, and the verdict.
fn follow(
    p: &ControlParams,
    planner: &mut Planner,
    req: &PlanRequest,
    obstacles: &ObstacleSet,
    target_orientation: f64,
    (orientation, angular_vel): (f64, f64),
    measured: DVec2,
) -> (RobotCmd, Option<Composed2d>, Verdict) {
    let stop = RobotCmd::moving(req.id, Motion::STOP);
    let Ok(res) = planner.plan(req, obstacles) else {
        return (stop, None, Verdict::PlanError);
    };
    let traj = res.trajectory;
    let la = p.lookahead;
    let mut vel = traj.velocity(la) + p.position_gain * (res.start_pos - measured);
    let mut verdict = Verdict::Free;
    match res.safety {
        Safety::Free => {}
        Safety::ReduceSpeed { vmax, .. } => {
            vel = vel.clamp_length_max(vmax.max(0.0));
            verdict = Verdict::ReducedSpeed;
        }
        Safety::EmergencyBrake { .. } => {
            vel = DVec2::ZERO;
            verdict = Verdict::EmergencyBrake;
        }
    }
    let vel = vel.clamp_length_max(req.limits.vmax);
    let angular =
        match TrajOrientation::new(orientation, angular_vel, target_orientation, p.rot_limits) {
            Ok(o) => {
                o.velocity(la) + p.orientation_gain * wrap_angle(o.position(0.0) - orientation)
            }
            Err(_) => 0.0,
        };
    let angular = angular.clamp(-p.rot_limits.vmax, p.rot_limits.vmax);
    if !(vel.is_finite() && angular.is_finite()) {
        return (stop, None, Verdict::PlanError);
    }
    // Local frame at the orientation the robot will have halfway through the look-ahead.
    let heading = orientation + angular_vel * la * 0.5;
    let local = DVec2::from_angle(-heading).rotate(vel);
    let cmd = RobotCmd::moving(
        req.id,
        Motion::Local {
            forward: local.x,
            left: local.y,
            angular,
        },
    );
    (cmd, Some(traj), verdict)
}

#[cfg(test)]
mod tests;
